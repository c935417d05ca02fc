// Every warp on a 4x3 grid of tiles viewed head-on with ambient 1, so
// pixels are warped pattern values through a colour map.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#declare Ramp = color_map { [0 rgb <0, 0, 0.2>] [0.5 rgb <1, 0.5, 0>] [1 rgb 1] }
#default { finish { ambient 1 diffuse 0 } }
#macro Tile(Col, Row, Pig)
  box { <-2 + Col, 0.5 - Row, 0>, <-1 + Col, 1.5 - Row, 1> pigment { Pig } }
#end
#macro At(Col, Row) translate <-1.5 + Col, 1 - Row, 0> #end
Tile(0, 0, pigment { gradient x color_map { Ramp } scale 0.3 warp { repeat x*0.25 offset y*0.1 flip x } At(0, 0) })
Tile(1, 0, pigment { checker rgb 0 rgb 1 scale 0.1 warp { black_hole <0, 0, 0>, 0.45 strength 1.5 falloff 2 } At(1, 0) })
Tile(2, 0, pigment { checker rgb 0 rgb 1 scale 0.1 warp { black_hole <0, 0, 0>, 0.4 strength 1 inverse } At(2, 0) })
Tile(3, 0, pigment { spotted color_map { Ramp } scale 0.2 warp { turbulence 0.4 octaves 3 omega 0.6 lambda 2.5 } At(3, 0) })
Tile(0, 1, pigment { checker rgb 0 rgb 1 scale 0.125 warp { cylindrical orientation y dist_exp 1 } scale 0.3 At(0, 1) })
Tile(1, 1, pigment { checker rgb 0 rgb 1 scale 0.125 warp { spherical orientation z dist_exp 0.5 } scale 0.3 At(1, 1) })
Tile(2, 1, pigment { checker rgb 0 rgb 1 scale 0.125 warp { toroidal orientation z major_radius 0.3 } scale 0.5 At(2, 1) })
Tile(3, 1, pigment { gradient x color_map { Ramp } warp { planar z, 0.2 } scale 0.3 At(3, 1) })
Tile(0, 2, pigment { checker rgb 0 rgb 1 scale 0.2 warp { cubic } scale 0.4 At(0, 2) })
Tile(1, 2, pigment { gradient x color_map { Ramp } warp { repeat y*0.3 flip y } rotate z*30 warp { turbulence 0.2 } scale 0.5 At(1, 2) })
Tile(2, 2, pigment { bozo color_map { Ramp } turbulence 0.5 warp { repeat x*0.3 } scale 0.4 At(2, 2) })
Tile(3, 2, pigment { onion color_map { Ramp } warp { black_hole <0.2, 0.1, 0>, 0.5 strength 2 falloff 1 inverse } scale 0.6 At(3, 2) })
