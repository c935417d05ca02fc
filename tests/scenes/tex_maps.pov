// Image maps from a 4-bit palette PNG (map types 0, 1, 2), a texture
// average and layered textures: checks palette decoding, the mapping
// directions and texture blending against POV-Ray.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 0, -6> look_at 0 right x*4/3 angle 60 }
light_source { <-5, 5, -10> rgb 1 }
#declare Img = "tex_palette.png"
sphere { <-1.6, 0.9, 0>, 0.8 pigment { image_map { png Img map_type 1 } } }
cylinder { <0, 0.2, 0>, <0, 1.6, 0>, 0.7 pigment { image_map { png Img map_type 2 } scale <1, 1.4, 1> translate y*0.2 } }
box { <1, 0.2, 0>, <2.4, 1.6, 0.1> pigment { image_map { png Img interpolate 2 } scale 1.4 translate <1, 0.2, 0> } }
box { <-2.4, -1.6, 0>, <-0.9, -0.1, 0.1>
  texture { average texture_map {
    [1 pigment { rgb <1, 0, 0> } finish { phong 1 }]
    [2 pigment { checker rgb 1 rgb 0 scale 0.3 }] } } }
box { <-0.7, -1.6, 0>, <0.8, -0.1, 0.1>
  texture { pigment { gradient x color_map { [0 rgb <0, 0, 1>] [1 rgb <0, 1, 0>] } } }
  texture { pigment { hexagon rgbt <1, 1, 1, 1> rgbt <1, 0, 0, 0.5> rgbt <0, 0, 0, 0> scale 0.2 } } }
box { <1, -1.6, 0>, <2.4, -0.1, 0.1> pigment { marble scale 0.5 } normal { wrinkles 0.5 scale 0.3 } }
