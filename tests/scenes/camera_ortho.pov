// An orthographic camera looking down at an angle.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { orthographic location <5, 6, -5> right 8*x*4/3 up 8*y look_at <0, 0, 0> }
light_source { <-5, 10, -3> color rgb 1 }
plane { y, 0 pigment { checker color rgb 0.9 color rgb 0.4 } }
box { <-1, 0, -1>, <1, 2, 1> pigment { color rgb <0.8, 0.3, 0.2> } }
sphere { <2.5, 1, 1>, 1 pigment { color rgb <0.2, 0.7, 0.3> } }
cylinder { <-2.5, 0, 2>, <-2.5, 3, 2>, 0.5 pigment { color rgb <0.2, 0.3, 0.9> } }
