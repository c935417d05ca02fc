// The Penrose tilings 26 (kites and darts) and 27 (rhombs), x-z plane turned to face the
// camera, ambient 1 through a grey ramp, so pixels are pattern values. Top row: around the
// origin (the five-fold centre); middle: around (1000, -700); bottom: around (-61234, 98765),
// to check the global layout (docs/noise.md, "Penrose tilings").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(N, X, Z, At)
  box { <X, Z, 0>, <X + 2, Z + 1, 1>
    pigment { tiling N color_map { Ramp } translate -At scale 0.3 rotate -90*x
      translate <X + 1, Z + 0.5, 0> }
    finish { Lit } }
#end
Panel(26, -2, 0.5, <0, 0, 0>) Panel(27, 0, 0.5, <0, 0, 0>)
Panel(26, -2, -0.5, <1000, 0, -700>) Panel(27, 0, -0.5, <1000, 0, -700>)
Panel(26, -2, -1.5, <-61234, 0, 98765>) Panel(27, 0, -1.5, <-61234, 0, 98765>)
