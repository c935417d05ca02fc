// Absorbing media: constant and patterned density, with their shadows.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2, -6> look_at <0, 0.3, 0> angle 55 }
background { rgb <0.7, 0.8, 1> }
light_source { <3, 8, -4> rgb 1 }
plane { y, -1 pigment { checker rgb 1 rgb 0.4 } }
sphere { <-1.3, 0.2, 0>, 1.1 pigment { rgbt 1 } hollow
  interior { media { absorption <0.9, 0.4, 0.2> } } }
box { <0.3, -0.99, -0.9>, <2.3, 1.2, 0.9> pigment { rgbt 1 } hollow
  interior { media { absorption 2.5
    density { gradient x color_map { [0 rgb 0] [1 rgb 1] } translate <0.3, 0, 0> scale 2 } } } }
