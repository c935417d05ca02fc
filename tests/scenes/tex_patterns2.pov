// More pigment patterns on a 5x4 grid of tiles viewed head-on with
// ambient 1, so pixels are pattern values through a colour map: the
// fractals with their colourings, quilted, triangular, object,
// density_file, image_pattern, a plain function, and the wave forms,
// frequency/phase and turbulence parameters every pattern takes.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*5 up y*4 }
#declare Ramp = color_map { [0 rgb 0] [1 rgb 1] }
#declare Hot = color_map { [0 rgb <0, 0, 0.3>] [0.3 rgb <1, 0, 0>] [0.6 rgb <1, 1, 0>] [1 rgb 1] }
#default { finish { ambient 1 diffuse 0 } }
#macro Tile(Col, Row, Pig)
  box { <-2.5 + Col, 1 - Row, 0>, <-1.5 + Col, 2 - Row, 1> pigment { Pig } }
#end
#macro At(Col, Row) translate <-2 + Col, 1.5 - Row, 0> #end
Tile(0, 0, pigment { mandel 30 color_map { Hot } scale 0.45 translate <-0.2, 0, 0> At(0, 0) })
Tile(1, 0, pigment { mandel 20 exponent 3 interior 1, 1 exterior 2, 0.5 color_map { Hot } scale 0.5 At(1, 0) })
Tile(2, 0, pigment { julia <0.3, 0.4>, 30 interior 6, 0.7 exterior 6, 0.2 color_map { Hot } scale 0.35 At(2, 0) })
Tile(3, 0, pigment { magnet 1 mandel 40 exterior 5, 0.3 color_map { Hot } scale 0.9 translate <0.8, 0, 0> At(3, 0) })
Tile(4, 0, pigment { magnet 2 julia <0.3, 0.4>, 40 interior 1, 1 color_map { Hot } scale 0.4 At(4, 0) })
Tile(0, 1, pigment { quilted color_map { Ramp } scale 0.3 translate z*0.1 })
Tile(1, 1, pigment { quilted control0 0.2 control1 0.9 color_map { Ramp } scale 0.3 translate z*0.4 })
Tile(2, 1, pigment { triangular scale 0.15 translate z*0.05 })
Tile(3, 1, pigment { object { sphere { 0, 0.4 scale <1, 0.6, 1> } rgb <0, 0, 1>, rgb <1, 0.5, 0> } At(3, 1) })
Tile(4, 1, pigment { density_file df3 "tex_density.df3" interpolate 1 color_map { Hot } translate <-0.5, -0.5, -0.5> At(4, 1) })
Tile(0, 2, pigment { image_pattern { png "tex_palette.png" } color_map { Ramp } translate <-2.5, -0.5, 0> })
Tile(1, 2, pigment { function { x * y } color_map { Ramp } scale 0.5 translate <-1.5, 0.5, 0> })
Tile(2, 2, pigment { gradient x sine_wave frequency 3 phase 0.2 color_map { Ramp } })
Tile(3, 2, pigment { gradient x scallop_wave frequency 2 color_map { Ramp } })
Tile(4, 2, pigment { gradient x cubic_wave frequency 2 phase 0.5 color_map { Ramp } })
Tile(0, 3, pigment { gradient x poly_wave 3 frequency 2 color_map { Ramp } })
Tile(1, 3, pigment { gradient y triangle_wave frequency 3 color_map { Ramp } })
Tile(2, 3, pigment { bozo turbulence 0.6 octaves 3 omega 0.7 lambda 3 color_map { Ramp } scale 0.3 })
Tile(3, 3, pigment { granite turbulence <0.3, 0.1, 0> octaves 2 color_map { Ramp } noise_generator 1 })
Tile(4, 3, pigment { marble turbulence 0.8 octaves 4 lambda 2.5 color_map { Ramp } scale 0.4 })
