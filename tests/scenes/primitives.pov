// box, cylinder, cone, torus and disc with default and explicit finishes.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -9> look_at <0, 0.5, 0> angle 50 }
light_source { <-6, 10, -8> color rgb 1 }
light_source { <6, 6, -4> color rgb 0.4 }
plane { y, 0 pigment { color rgb 0.8 } }
box { <-3.5, 0, -0.5>, <-2.5, 1, 0.5> pigment { color rgb <0.2, 0.6, 0.9> } }
cylinder { <-1.2, 0, 0>, <-1.2, 1.5, 0>, 0.5 pigment { color rgb <0.9, 0.8, 0.2> } finish { specular 0.6 roughness 0.02 } }
cone { <0.4, 0, 0>, 0.6, <0.4, 1.6, 0>, 0 pigment { color rgb <0.3, 0.9, 0.3> } }
torus { 0.7, 0.25 rotate 45*x translate <2.3, 0.9, 0> pigment { color rgb <0.9, 0.3, 0.8> } finish { phong 1 } }
disc { <0, 0.01, -2.2>, y, 1.0, 0.4 pigment { color rgb <0.9, 0.4, 0.1> } }
