// A camera normal and a sheared camera (transforms apply after look_at).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -7> right x*image_width/image_height angle 60
  transform { matrix <1,0,0, 0,1,-0.15, 0,0,1, 0,0,0> } rotate <0, 5, 0> look_at <0, 1, 0>
  normal { spherical 0.3 scale 0.3 } }
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.3 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, 3>, <3, 3, 4> pigment { color rgb <0.4, 0.6, 1> } }
