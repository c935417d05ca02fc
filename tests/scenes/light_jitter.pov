// A jittered adaptive area light (POV-Ray's jitter is random: compared
// with a tolerance), looks_like, and a light projected through a box.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 6, -9> look_at <0, 0.5, 0> angle 55 }
light_source { <-3, 7, -3> color rgb 0.6 area_light <2, 0, 0>, <0, 0, 2>, 8, 8 adaptive 1 jitter
  looks_like { sphere { 0, 0.3 pigment { color rgb <1, 1, 0.6> } finish { ambient 1 diffuse 0 } } } }
light_source { <3, 8, 0> color rgb 0.7
  projected_through { box { <2.2, 4, -0.8>, <3.8, 4.2, 0.8> } } }
plane { y, 0 pigment { color rgb 1 } }
sphere { <-1.5, 1, 0>, 1 pigment { color rgb <0.7, 1, 0.7> } }
