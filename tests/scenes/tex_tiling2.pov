// tiling 7 to 15 (its x-z plane turned to face the camera) with ambient 1 through a grey
// ramp, so pixels are pattern values: tile layout, tile types and bevels
// (docs/noise.md, "Tiling").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(N, X, Z)
  box { <X, Z, 0>, <X + 4/3, Z + 1, 1>
    pigment { tiling N color_map { Ramp } scale 0.22 translate <0.13, 0, 0.21> rotate -90*x }
    finish { Lit } }
#end
Panel(7, -2, 0.5) Panel(8, -2/3, 0.5) Panel(9, 2/3, 0.5)
Panel(10, -2, -0.5) Panel(11, -2/3, -0.5) Panel(12, 2/3, -0.5)
Panel(13, -2, -1.5) Panel(14, -2/3, -1.5) Panel(15, 2/3, -1.5)
