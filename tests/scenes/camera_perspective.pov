// Perspective camera with sky, angle, right and up.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <2, 3, -6> sky <0.3, 1, 0> right x*image_width/image_height up y angle 70 look_at <0, 1, 0> }
light_source { <-5, 8, -6> color rgb 1 }
plane { y, 0 pigment { checker color rgb <0.9, 0.9, 0.6> color rgb <0.3, 0.3, 0.5> } }
sphere { <0, 1, 0>, 1 pigment { color rgb <0.9, 0.5, 0.1> } }
box { <1.5, 0, 1>, <2.5, 3, 2> pigment { color rgb <0.2, 0.8, 0.8> } }
cone { <-2, 0, 1>, 0.8, <-2, 2, 1>, 0 pigment { color rgb <0.8, 0.2, 0.8> } }
