// pavement with polyominoes: squares of 2 to 6 tiles, several patterns,
// default corners (the x-z plane turned to face the camera), ambient 1
// through a grey ramp, so pixels are pattern values (docs/noise.md,
// "Pavement").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(Tiles, Number, X, Y)
  box { <X, Y, 0>, <X + 1, Y + 1, 1>
    pigment { pavement number_of_sides 4 number_of_tiles Tiles pattern Number
      color_map { Ramp } scale 0.11 translate <0.037 * Number, 0, 0.05 * Tiles> rotate -90*x }
    finish { Lit } }
#end
Panel(2, 1, -2, 0.5) Panel(3, 2, -1, 0.5) Panel(4, 2, 0, 0.5) Panel(4, 3, 1, 0.5)
Panel(4, 5, -2, -0.5) Panel(5, 3, -1, -0.5) Panel(5, 6, 0, -0.5) Panel(5, 8, 1, -0.5)
Panel(5, 12, -2, -1.5) Panel(6, 17, -1, -1.5) Panel(6, 34, 0, -1.5) Panel(6, 35, 1, -1.5)
