// The camera inside a solid (not hollow) sphere: its rays see no fog until
// they leave it; a light without media_attenuation is not dimmed.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -10> look_at <0, 1, 0> angle 60 }
fog { color rgb <0.7, 0.3, 0.2> distance 6 }
sphere { <0, 2, -10>, 6 pigment { rgbt 1 } finish { ambient 0 diffuse 0 } }
plane { y, 0 pigment { checker rgb 1 rgb <0.1, 0.2, 0.6> scale 2 } hollow }
box { <-6, 0, 4>, <6, 5, 5> pigment { rgb <0.9, 0.8, 0.2> } }
light_source { <5, 20, -10> rgb 1 }
