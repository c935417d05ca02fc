// Pigment patterns on a 5x4 grid of tiles viewed head-on with ambient 1,
// so pixels are pattern values through a colour map: checks each
// pattern's geometry and the default colour maps against POV-Ray's.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*5 up y*4 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#default { finish { ambient 1 diffuse 0 } }
#macro Tile(Col, Row, Pig)
  box { <-2.5 + Col, 1 - Row, 0>, <-1.5 + Col, 2 - Row, 1> pigment { Pig } }
#end
Tile(0, 0, pigment { boxed color_map { Ramp } scale 0.4 translate <-2, 1.5, 0> })
Tile(1, 0, pigment { brick scale 0.04 })
Tile(2, 0, pigment { checker scale 0.2 })
Tile(3, 0, pigment { cylindrical color_map { Ramp } scale 0.5 translate <1, 0, 1.5> })
Tile(4, 0, pigment { gradient <1, 1, 0> color_map { Ramp } frequency 2 })
Tile(0, 1, pigment { hexagon scale 0.12 translate z*0.05 })
Tile(1, 1, pigment { leopard color_map { Ramp } scale 0.05 })
Tile(2, 1, pigment { onion color_map { Ramp } scale 0.3 })
Tile(3, 1, pigment { planar color_map { Ramp } rotate x*90 scale 0.3 translate y*0.5 })
Tile(4, 1, pigment { radial frequency 5 translate <2, 0.5, 0> })
Tile(0, 2, pigment { spherical color_map { Ramp } scale 0.6 translate <-2, -0.5, 0> })
Tile(1, 2, pigment { spiral1 3 color_map { Ramp } rotate x*90 translate <-1, -0.5, 0> })
Tile(2, 2, pigment { square scale 0.2 })
Tile(3, 2, pigment { dents color_map { Ramp } scale 0.3 })
Tile(4, 2, pigment { wrinkles color_map { Ramp } scale 0.3 })
Tile(0, 3, pigment { bozo scale 0.3 })
Tile(1, 3, pigment { agate scale 0.5 })
Tile(2, 3, pigment { wood scale 0.1 })
Tile(3, 3, pigment { pigment_pattern { checker rgb 0.2 rgb <1, 1, 0> scale 0.25 } color_map { Ramp } })
Tile(4, 3, pigment { function { abs(x) * 2 } color_map { Ramp } })
