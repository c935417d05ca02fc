// Focal blur: POV-Ray's lens samples are random, so this is compared with
// a tolerance; the sharp plane goes through the sphere.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -7> look_at <0, 1, 0> angle 50
  aperture 0.6 blur_samples 8, 40 focal_point <0, 1, 0> confidence 0.95 variance 1/1000 }
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.3 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, 3>, <3, 3, 4> pigment { color rgb <0.4, 0.6, 1> } }
cylinder { <-2, 0, -3>, <-2, 2, -3>, 0.4 pigment { color rgb <0.5, 1, 0.5> } }
