// crackle (forms, metrics, offset, solid) and cells viewed head-on with
// ambient 1, so pixels are pattern values through a grey ramp: checks
// strahl's feature points (docs/noise.md, "Crackle and cells").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
box { <-2, 0, 0>, <-2/3, 1.5, 1> pigment { crackle color_map { Ramp } scale 0.3 } finish { Lit } }
box { <-2/3, 0, 0>, <2/3, 1.5, 1> pigment { crackle form <1, 0, 0> metric 1 color_map { Ramp } scale 0.3 } finish { Lit } }
box { <2/3, 0, 0>, <2, 1.5, 1> pigment { crackle form <0, 0.5, 0.3> metric 2.5 offset 0.3 color_map { Ramp } scale 0.3 } finish { Lit } }
box { <-2, -1.5, 0>, <-2/3, 0, 1> pigment { crackle solid scale 0.3 color_map { Ramp } } finish { Lit } }
box { <-2/3, -1.5, 0>, <2/3, 0, 1> pigment { cells scale 0.2 color_map { Ramp } } finish { Lit } }
box { <2/3, -1.5, 0>, <2, 0, 1> pigment { crackle turbulence 0.3 scale 0.5 color_map { Ramp } } finish { Lit } }
