// image_map from every file format (PNG, JPEG, GIF, TGA, PPM, PGM; images
// made by tex_image_formats.py), map_type 0, 1 and 2, interpolate, once,
// filter/transmit all and a GIF palette entry made transparent.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -10> look_at 0 right x*8 up y*6 }
light_source { <-10, 10, -20> rgb 1 }
background { rgb <0.1, 0.3, 0.1> }
#macro Tile(I, J, P)
  box { <-0.9, -0.9, 0>, <0.9, 0.9, 0.1> pigment { P } finish { ambient 0.4 diffuse 0.6 }
    translate <-3 + I*2, 2 - J*2, 0> }
#end
#declare Flat = pigment { image_map { png "tex_img.png" } translate -0.5 scale 1.8 }
Tile(0, 0, pigment { image_map { png "tex_img.png" } translate -0.5 scale 1.8 })
Tile(1, 0, pigment { image_map { jpeg "tex_img.jpg" } translate -0.5 scale 1.8 })
Tile(2, 0, pigment { image_map { gif "tex_img.gif" } translate -0.5 scale 1.8 })
Tile(3, 0, pigment { image_map { tga "tex_img.tga" interpolate 2 } translate -0.5 scale 1.8 })
Tile(0, 1, pigment { image_map { ppm "tex_img.ppm" interpolate 4 } translate -0.5 scale 1.8 })
Tile(1, 1, pigment { image_map { pgm "tex_img.pgm" } translate -0.5 scale 1.8 })
Tile(2, 1, pigment { image_map { gif "tex_img.gif" filter 3, 0.8 transmit 5, 0.6 } translate -0.5 scale 1.8 })
Tile(3, 1, pigment { image_map { png "tex_img.png" once transmit all 0.3 } translate -0.5 scale 0.9 })
sphere { <-3, -2, 0>, 0.9 pigment { image_map { png "tex_img.png" map_type 1 } } rotate y*30 }
cylinder { <-1, -2.8, 0>, <-1, -1.2, 0>, 0.8 pigment { image_map { jpeg "tex_img.jpg" map_type 2 } scale <1, 1.6, 1> translate -2.8*y } }
sphere { <3, -2, 0>, 0.9 pigment { image_map { gif "tex_img.gif" map_type 1 interpolate 2 } } }
