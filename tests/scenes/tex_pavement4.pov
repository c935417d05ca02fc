// pavement corner shapes: squares, triangles and hexagons with exterior,
// interior and form 1 and 2 (and form 3 on squares, and values POV-Ray
// reduces: form 7 is 3, exterior -2 is 2), the x-z plane turned to face
// the camera, ambient 1 through a grey ramp, so pixels are pattern values
// (docs/noise.md, "Pavement").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(Sides, Tiles, Number, Ext, Int, Form, X, Y)
  box { <X, Y, 0>, <X + 1, Y + 1, 1>
    pigment { pavement number_of_sides Sides number_of_tiles Tiles pattern Number
      exterior Ext interior Int form Form
      color_map { Ramp } scale 0.2 translate <0.037 * Number, 0, 0.05 * Tiles> rotate -90*x }
    finish { Lit } }
#end
Panel(4, 3, 2, 1, 0, 1, -2, 0.5) Panel(4, 4, 3, 2, 1, 2, -1, 0.5)
Panel(4, 5, 3, 1, 2, 3, 0, 0.5) Panel(4, 6, 20, -2, 1, 7, 1, 0.5)
Panel(3, 1, 1, 1, 0, 0, -2, -0.5) Panel(3, 4, 2, 2, 1, 1, -1, -0.5)
Panel(3, 6, 3, 1, 2, 2, 0, -0.5) Panel(3, 6, 10, 2, 1, 2, 1, -0.5)
Panel(6, 1, 1, 0, 0, 2, -2, -1.5) Panel(6, 3, 2, 0, 1, 1, -1, -1.5)
Panel(6, 4, 6, 0, 2, 2, 0, -1.5) Panel(6, 5, 22, 0, 1, 2, 1, -1.5)
