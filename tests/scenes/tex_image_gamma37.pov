// Image colours under assumed_gamma 2.2 with #version 3.7: POV-Ray 3.7
// decodes an image into the working space (so it looks the same whatever
// assumed_gamma is); a scene declaring a version below 3.7 takes the file's
// values as they are. The plain colours follow assumed_gamma as usual.
#version 3.7;
global_settings { assumed_gamma 2.2 }
camera { location <0, 0, -6> look_at 0 right x*4/3 angle 60 }
light_source { <-5, 5, -10> rgb 1 }
box { <-2.6, -1.2, 0>, <-0.2, 1.2, 0.1> pigment { image_map { png "tex_img.png" } scale 2.4 translate <-2.6, -1.2, 0> } finish { ambient 1 diffuse 0 } }
box { <0.2, -1.2, 0>, <2.6, 1.2, 0.1> pigment { image_map { png "tex_palette.png" interpolate 2 } scale 2.4 translate <0.2, -1.2, 0> } }
sphere { <0, -1.8, -1>, 0.5 pigment { rgb <0.5, 0.3, 0.2> } }
