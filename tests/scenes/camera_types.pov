// The scene every camera_* golden case looks at; the camera comes from the
// options (Declare=CAM=n).
#version 3.7;
global_settings { assumed_gamma 1.0 }
#ifndef (CAM) #declare CAM = 0; #end
#declare L = <1, 2.5, -6>;
#declare A = <0, 1, 0>;
camera {
  #switch (CAM)
  #case (1) fisheye angle 200 #break
  #case (2) ultra_wide_angle angle 200 #break
  #case (3) panoramic #break
  #case (4) spherical angle 300, 150 #break
  #case (5) cylinder 1 angle 120 #break
  #case (6) cylinder 2 angle 90 #break
  #case (7) cylinder 3 angle 120 #break
  #case (8) cylinder 4 angle 90 #break
  #case (9) orthographic angle 50 #break
  #case (10) omnimax #break
  #end
  location L right x*image_width/image_height rotate <0, 10, 0> look_at A
}
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.4 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, -1>, <3, 3, 1> pigment { color rgb <0.4, 0.6, 1> } }
cylinder { <-3, 0, 1>, <-3, 4, 1>, 0.5 pigment { color rgb <0.5, 1, 0.5> } }
sky_sphere { pigment { gradient y color_map { [0 color rgb <0.6, 0.7, 1>] [1 color rgb <0.1, 0.2, 0.6>] } } }
