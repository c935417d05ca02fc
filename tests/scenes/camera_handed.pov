// Camera handedness: unusual right/up/direction/sky sets with look_at
// (Declare=HAND=n). POV-Ray keeps the left-handed view only when
// (up x direction) . right is positive before look_at; a degenerate set
// (up z with the default direction, as in objects/prism3.inc) mirrors.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#ifndef (HAND) #declare HAND = 0; #end
camera {
  location <-6, 5, -7>
  #switch (HAND)
  #case (1) right x*image_width/image_height up z #break
  #case (2) right -x*image_width/image_height up y #break
  #case (3) right x*image_width/image_height up -y #break
  #case (4) direction -z right x*image_width/image_height up y #break
  #case (5) right z*image_width/image_height up x sky z #break
  #else right x*image_width/image_height up y
  #end
  look_at <0, 1, 0>
  angle 50
}
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.4 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, -1>, <3, 3, 1> pigment { color rgb <0.4, 0.6, 1> } }
cylinder { <-3, 0, 1>, <-3, 4, 1>, 0.5 pigment { color rgb <0.5, 1, 0.5> } }
text { ttf "timrom.ttf" "R" 0.2, 0 scale 2 translate <-1, 0, 3> pigment { color rgb <1, 1, 0.2> } }
