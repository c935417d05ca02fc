// Maps on a 4x3 grid of tiles viewed head-on with ambient 1: material_map
// (palette indices choose textures; an index one past the last takes the last, later ones wrap around), pigment_map,
// texture_map, a colour map with a sine wave, block patterns given
// pigments, and average.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#default { finish { ambient 1 diffuse 0 } }
#macro Tile(Col, Row, Tex)
  box { <-2 + Col, 0.5 - Row, 0>, <-1 + Col, 1.5 - Row, 1> texture { Tex } }
#end
#macro At(Col, Row) translate <-2 + Col, 0.5 - Row, 0> #end
#declare T1 = texture { pigment { rgb <1, 0.2, 0.1> } }
#declare T2 = texture { pigment { checker rgb 1 rgb <0, 0, 0.5> scale 0.1 } }
#declare T3 = texture { pigment { gradient y color_map { [0 rgb <0, 1, 0>] [1 rgb <0, 0, 1>] } scale 0.3 } }
Tile(0, 0, texture { material_map { png "tex_palette.png" texture { T1 } texture { T2 } texture { T3 } } At(0, 0) })
Tile(1, 0, texture { material_map { png "tex_palette.png" texture { T3 } texture { T1 } } scale 0.5 At(1, 0) })
Tile(2, 0, texture { gradient x texture_map { [0.3 T1] [0.7 T3] } At(2, 0) })
Tile(3, 0, texture { checker texture { T1 } texture { T3 } scale 0.25 })
Tile(0, 1, texture { pigment { gradient y pigment_map { [0 rgb <1, 1, 0>] [0.5 checker rgb 0 rgb 1 scale 0.1] [1 rgb <0, 0.5, 1>] } At(0, 1) } })
Tile(1, 1, texture { pigment { hexagon pigment { rgb <1, 0, 0> } pigment { bozo scale 0.1 } pigment { rgb <0, 0, 1> } translate z*0.3 scale 0.15 } })
Tile(2, 1, texture { pigment { radial color_map { [0 rgb 0] [1 rgb <1, 0.7, 0.2>] } sine_wave frequency 6 At(2, 1) translate <0.5, 0.5, 0> } })
Tile(3, 1, texture { pigment { average pigment_map { [1 gradient x color_map { [0 rgb 0] [1 rgb <1, 0, 0>] }] [2 gradient y color_map { [0 rgb 0] [1 rgb <0, 1, 1>] }] } At(3, 1) } })
Tile(0, 2, texture { pigment { brick pigment { rgb 0.8 } pigment { granite color_map { [0 rgb <0.5, 0, 0>] [1 rgb <1, 0.6, 0.4>] } } scale 0.03 } })
Tile(1, 2, texture { pigment { marble color_map { [0 rgb 0] [0.3 rgb <0.2, 0.2, 1>] [0.3 rgb <1, 1, 0>] [1 rgb 1] } turbulence 0.4 phase 0.3 frequency 2 scale 0.5 } })
Tile(2, 2, texture { pigment { onion color_map { [0 rgbf <1, 0, 0, 0.5>] [1 rgbt <0, 0, 1, 0.5>] } scale 0.3 At(2, 2) translate <0.5, 0.5, 0> } })
Tile(3, 2, texture { pigment { spherical pigment_map { [0 rgb 0] [1 wood color_map { [0 rgb <0.6, 0.3, 0.1>] [1 rgb <1, 0.8, 0.5>] } scale 0.05] } scale 0.5 At(3, 2) translate <0.5, 0.5, 0> } })
