// look_at turns the camera after every other item of the block: right, up,
// direction and sky written after it still count (here the camera looks
// back along -z, where right x*4/3 written last must not mirror the view).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0.6, 0.8, 4> look_at <0, 0.3, 0> right x*image_width/image_height sky <0.1, 1, 0> angle 50 }
light_source { <3, 5, 6> rgb 1 }
plane { y, -1 pigment { checker rgb 0.9, rgb 0.3 } }
sphere { <-1, 0, 0>, 0.8 pigment { rgb <1, 0.2, 0.1> } finish { phong 0.6 } }
box { <0.3, -1, -0.5>, <1.5, 0.6, 0.5> pigment { agate } }
