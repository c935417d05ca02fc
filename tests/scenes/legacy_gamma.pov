// A pre-3.7 scene: no assumed_gamma, so no gamma correction; a background.
#version 3.6;
camera { location <0, 1.5, -5> look_at <0, 1, 0> }
light_source { <-5, 8, -6> color rgb 1 }
background { color rgb <0.4, 0.5, 0.6> }
sphere { <0, 1, 0>, 1 pigment { color rgb <0.7, 0.4, 0.2> } finish { phong 0.6 } }
plane { y, 0 pigment { color rgb <0.5, 0.6, 0.5> } }
