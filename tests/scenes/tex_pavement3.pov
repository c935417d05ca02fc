// pavement with polyiamonds and polyhexes: triangles of 2 to 6 tiles and
// hexagons of 2 to 5, several patterns, default corners (the x-z plane
// turned to face the camera), ambient 1 through a grey ramp, so pixels
// are pattern values (docs/noise.md, "Pavement").
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Lit = finish { ambient 1 diffuse 0 }
#macro Panel(Sides, Tiles, Number, X, Y)
  box { <X, Y, 0>, <X + 1, Y + 1, 1>
    pigment { pavement number_of_sides Sides number_of_tiles Tiles pattern Number
      color_map { Ramp } scale 0.13 translate <0.041 * Number, 0, 0.05 * Tiles> rotate -90*x }
    finish { Lit } }
#end
Panel(3, 2, 1, -2, 0.5) Panel(3, 3, 1, -1, 0.5) Panel(3, 4, 2, 0, 0.5) Panel(3, 5, 3, 1, 0.5)
Panel(3, 6, 7, -2, -0.5) Panel(3, 6, 12, -1, -0.5) Panel(6, 2, 1, 0, -0.5) Panel(6, 3, 2, 1, -0.5)
Panel(6, 4, 1, -2, -1.5) Panel(6, 4, 6, -1, -1.5) Panel(6, 5, 8, 0, -1.5) Panel(6, 5, 22, 1, -1.5)
