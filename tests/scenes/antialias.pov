// High-contrast edges for the anti-aliasing tests.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -6> look_at <0, 0, 0> }
light_source { <-3, 8, -5> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0 scale 0.5 } }
sphere { <0, 0.8, 0>, 0.8 pigment { color rgb <1, 0.1, 0.1> } }
