// image_map / image_pattern filters as POV-Ray 3.7 draws them (measured,
// docs/noise.md "Image filters"): interpolate 2 (bilinear), 3 (Catmull-Rom),
// 4 (inverse-square), `once` edges, map_type 0, 1, 2 and 5, alpha with
// `transmit all`, an 8-bit grey PNG's whole levels, image_pattern's
// use_alpha. Images made by tex_image_filters.py. (interpolate 3 reads
// the image without alpha: POV-Ray's transparency there is not matched.)
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -10> look_at 0 right x*8 up y*6 }
light_source { <-10, 10, -20> rgb 1 }
background { rgb <0.1, 0.3, 0.5> }
#macro Tile(I, J, P)
  box { <-0.9, -0.9, 0>, <0.9, 0.9, 0.1> pigment { P } finish { ambient 1 diffuse 0 }
    translate <-3 + I*2, 2 - J*2, 0> }
#end
Tile(0, 0, pigment { image_map { png "tex_imgf.png" } translate -0.5 scale 1.8 })
Tile(1, 0, pigment { image_map { png "tex_imgf.png" interpolate 2 } translate -0.5 scale 1.8 })
Tile(2, 0, pigment { image_map { png "tex_imgf_rgb.png" interpolate 3 } translate -0.5 scale 1.8 })
// (interpolate 4 picks its rows by the side of a texel centre the point
// is on, so the tiles keep the pixels off the centre rows.)
Tile(3, 0, pigment { image_map { png "tex_imgf.png" interpolate 4 } translate <-0.5, -0.45, 0> scale 1.8 })
// once: the image covers [0, 1]² only; the filters keep to its texels.
Tile(0, 1, pigment { image_map { png "tex_imgf_rgb.png" interpolate 3 once } translate -0.5 scale 1.2 })
Tile(1, 1, pigment { image_map { png "tex_imgf.png" interpolate 4 once transmit all 0.2 filter all 0.3 }
  translate -0.5 scale 1.2 })
Tile(2, 1, pigment { image_map { png "tex_imgf_grey.png" interpolate 2 } translate -0.5 scale 1.8 })
Tile(3, 1, pigment { image_pattern { png "tex_imgf.png" use_alpha interpolate 3 }
  color_map { [0 rgb <1, 0.5, 0>] [1 rgb <0, 0.2, 1>] } translate -0.5 scale 1.8 })
sphere { <-3, -2, 0>, 0.9 pigment { image_map { png "tex_imgf.png" map_type 1 interpolate 4 } } rotate y*30 }
cylinder { <-1, -2.8, 0>, <-1, -1.2, 0>, 0.8
  pigment { image_map { png "tex_imgf_rgb.png" map_type 2 interpolate 3 once } scale <1, 1.6, 1> translate -2.8*y } }
torus { 0.6, 0.3 pigment { image_map { png "tex_imgf.png" map_type 5 interpolate 2 } scale 0.6 }
  finish { ambient 1 diffuse 0 } rotate x*-60 translate <1, -2, 0> }
Tile(3, 2, pigment { image_pattern { png "tex_imgf_grey.png" interpolate 4 }
  color_map { [0 rgb 0] [1 rgb <1, 0.9, 0.6>] } translate <-0.5, -0.45, 0> scale 1.8 })
