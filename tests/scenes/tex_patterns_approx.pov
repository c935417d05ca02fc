// Patterns strahl does not reproduce exactly yet (issue 4), kept as
// regression checks at the similarity they reach: crackle with its form,
// metric, offset and solid, cells, waves, spiral2. (tiling and pavement
// are not implemented and only warn, so they are left out.)
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#default { finish { ambient 1 diffuse 0 } }
#macro Tile(Col, Row, Pig)
  box { <-2 + Col, 0.5 - Row, 0>, <-1 + Col, 1.5 - Row, 1> pigment { Pig } }
#end
Tile(0, 0, pigment { crackle color_map { Ramp } scale 0.25 })
Tile(1, 0, pigment { crackle form <1, 0, 0> color_map { Ramp } scale 0.25 })
Tile(2, 0, pigment { crackle metric 1 color_map { Ramp } scale 0.25 })
Tile(3, 0, pigment { crackle offset 0.5 color_map { Ramp } scale 0.25 })
Tile(0, 1, pigment { crackle solid color_map { Ramp } scale 0.25 })
Tile(1, 1, pigment { cells color_map { Ramp } scale 0.2 })
Tile(2, 1, pigment { waves color_map { Ramp } scale 0.3 })
Tile(3, 1, pigment { spiral2 4 color_map { Ramp } rotate x*90 scale 0.5 translate <1, -0.5, 0> })
Tile(0, 2, pigment { cells color_map { Ramp } scale 0.5 turbulence 0.3 })
Tile(1, 2, pigment { crackle form <0.5, 0.5, 0> metric 3 color_map { Ramp } scale 0.3 })
Tile(2, 2, pigment { wood color_map { Ramp } scale 0.2 })
Tile(3, 2, pigment { ripples color_map { Ramp } scale 0.3 })
