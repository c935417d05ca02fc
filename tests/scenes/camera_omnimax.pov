// omnimax: a wide view (the zenith at the top edge, 45 degrees below the
// horizon at the bottom edge) and, with Declare=TALL=1, a tall one (a circle
// cut 45 degrees below the horizon).
#version 3.7;
global_settings { assumed_gamma 1.0 }
#ifndef (TALL) #declare TALL = 0; #end
camera {
  omnimax
  location <1, 2.5, -6>
  #if (TALL) right x up 2*y #else right x*image_width/image_height up y #end
  look_at <0, 1.5, 0>
}
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.4 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, -1>, <3, 3, 1> pigment { color rgb <0.4, 0.6, 1> } }
cylinder { <-3, 0, 1>, <-3, 4, 1>, 0.5 pigment { color rgb <0.5, 1, 0.5> } }
sky_sphere { pigment { gradient y color_map { [0 color rgb <0.6, 0.7, 1>] [1 color rgb <0.1, 0.2, 0.6>] } } }
