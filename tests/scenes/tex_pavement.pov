// pavement with one triangle, square and hexagon (default corners; the
// x-z plane turned to face the camera) with ambient 1 through a grey ramp,
// so pixels are pattern values (docs/noise.md, "Pavement").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(Sides, X, Z)
  box { <X, Z, 0>, <X + 2, Z + 1.5, 1>
    pigment { pavement number_of_sides Sides color_map { Ramp } scale 0.3 translate <0.13, 0, 0.21> rotate -90*x }
    finish { Lit } }
#end
Panel(3, -2, 0) Panel(4, 0, 0) Panel(6, -2, -1.5)
box { <0, -1.5, 0>, <2, 0, 1>
  pigment { pavement number_of_sides 6 exterior 1 interior 2 color_map { Ramp } scale 0.5 rotate -90*x }
  finish { Lit } }
