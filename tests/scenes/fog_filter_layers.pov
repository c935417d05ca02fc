// Constant fogs with filter and transmit, layered (atmosphere.rs apply_fogs).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -12> look_at <0, 1, 0> angle 60 }
light_source { <-20, 40, -30> rgb 1 }
background { rgb <0.4, 0.6, 1.0> }
plane { y, 0 pigment { checker rgb <1, 0.9, 0.2> rgb <0.1, 0.5, 0.1> scale 2 } }
sphere { <-2, 1.5, 2>, 1.5 pigment { rgb <0.9, 0.1, 0.1> } }
sphere { <3, 1, 8>, 1 pigment { rgb <0.9, 0.9, 0.9> } }
fog { distance 30 rgbft <0.3, 0.5, 0.2, 0.7, 0.1> }
fog { distance 60 rgbft <0.5, 0.2, 0.1, 0.0, 0.4> }
