// Shadowless lights: they light diffusely but cast no shadows and, in
// POV-Ray 3.7, draw no phong or specular highlights.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -5> look_at <0, 0.3, 0> angle 50 }
light_source { <4, 5, -4> rgb 0.8 shadowless }
light_source { <-4, 4, -2> rgb 0.6 spotlight point_at <0, 0, 0> radius 15 falloff 25 shadowless }
light_source { <0, 6, -6> rgb 0.3 parallel point_at 0 }
plane { y, -1 pigment { checker rgb <0.9, 0.9, 0.8>, rgb <0.3, 0.4, 0.6> } }
sphere { <-1, 0, 0>, 1 pigment { rgb <1, 0.2, 0.1> } finish { phong 1 phong_size 40 } }
sphere { <1.2, -0.2, 0.5>, 0.8 pigment { rgb <0.2, 0.6, 1> } finish { specular 0.8 roughness 0.02 } }
