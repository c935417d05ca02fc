// A sphere that moves with the clock (the animation test of the render farm).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -6> look_at <0, 0.8, 0> }
light_source { <-5, 8, -6> color rgb 1 }
plane { y, 0 pigment { checker color rgb 0.9 color rgb 0.3 } }
sphere { <-2 + 4 * clock, 1, 0>, 0.8 pigment { color rgb <0.9, 0.3 + 0.5 * clock, 0.1> } }
