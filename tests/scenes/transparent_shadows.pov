// Shadows through filtering and transmitting objects are tinted.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 5, -8> look_at <0, 0.5, 0> }
light_source { <0, 10, -3> color rgb 1 }
plane { y, 0 pigment { color rgb 1 } }
box { <-3, 0.5, -0.6>, <-1.6, 1.9, 0.6> pigment { color rgbf <1, 0.2, 0.2, 0.9> } }
sphere { <0, 1.2, 0>, 0.8 pigment { color rgbt <0.2, 0.9, 0.2, 0.7> } }
cylinder { <2.2, 0.3, 0>, <2.2, 2, 0>, 0.6 pigment { color rgbft <0.2, 0.3, 1, 0.5, 0.3> } }
