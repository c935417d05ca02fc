// clipped_by, bounded_by, no_shadow, no_image, no_reflection, double_illuminate.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -9> look_at <0, 1, 0> angle 55 }
light_source { <-4, 9, -5> color rgb 1 }
plane { y, 0 pigment { color rgb 0.9 } }
plane { z, 3 pigment { color rgb 0.5 } finish { reflection 0.5 } }
sphere { <-3, 1, 0>, 1 clipped_by { plane { y, 1.3 } } pigment { color rgb <0.9, 0.3, 0.2> } }
sphere { <-1, 1, 0>, 0.9 bounded_by { box { <-2, 0, -1>, <0, 2, 1> } } no_shadow pigment { color rgb <0.2, 0.8, 0.3> } }
sphere { <1, 1, 0>, 0.9 no_image pigment { color rgb <0.2, 0.3, 0.9> } }
sphere { <3, 1, 0>, 0.9 no_reflection pigment { color rgb <0.9, 0.8, 0.2> } }
disc { <0, 3, -1>, <0, -1, -0.3>, 0.8 double_illuminate pigment { color rgb 0.8 } }
