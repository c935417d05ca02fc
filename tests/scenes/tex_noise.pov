// Noise-based pigments viewed head-on with ambient 1: pixel values are
// the pattern values (through a grey ramp), so this checks strahl's noise,
// turbulence and wave forms against POV-Ray's number for number.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
box { <-2, 0, 0>, <-2/3, 1.5, 1> pigment { bozo color_map { Ramp } scale 0.5 } finish { Lit } }
box { <-2/3, 0, 0>, <2/3, 1.5, 1> pigment { granite color_map { Ramp } } finish { Lit } }
box { <2/3, 0, 0>, <2, 1.5, 1> pigment { marble turbulence 0.5 color_map { Ramp } scale 0.7 } finish { Lit } }
box { <-2, -1.5, 0>, <-2/3, 0, 1> pigment { wood turbulence 0.3 color_map { Ramp } scale 0.3 } finish { Lit } }
box { <-2/3, -1.5, 0>, <2/3, 0, 1> pigment { agate color_map { Ramp } } finish { Lit } }
box { <2/3, -1.5, 0>, <2, 0, 1> pigment { spotted warp { turbulence 0.5 } scale 0.5 color_map { Ramp } } finish { Lit } }
