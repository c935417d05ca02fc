// Ground fogs (fog_type 2) with offset, alt and a tilted up vector, layered.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -12> look_at <0, 1.5, 0> angle 60 }
light_source { <-20, 40, -30> rgb 1 }
background { rgb <0.4, 0.6, 1.0> }
plane { y, 0 pigment { checker rgb <1, 0.9, 0.2> rgb <0.1, 0.5, 0.1> scale 2 } }
sphere { <-2, 1.5, 2>, 1.5 pigment { rgb <0.9, 0.1, 0.1> } }
box { <2, 0, 6>, <4, 6, 8> pigment { rgb <0.9, 0.9, 0.9> } }
fog { fog_type 2 distance 4 fog_offset 0.5 fog_alt 1.0 rgb <0.8, 0.8, 0.9> }
fog { fog_type 2 distance 20 fog_offset 2 fog_alt 3 rgbf <1, 0.5, 0.2, 0.5> up <0.2, 1, 0> rotate 10*z }
