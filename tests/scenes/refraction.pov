// Glass: refraction with ior, total internal reflection, fade, fresnel.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 10 }
camera { location <0, 2.5, -7> look_at <0, 1, 0> }
light_source { <-5, 8, -6> color rgb 1 }
plane { y, 0 pigment { checker color rgb <0.9, 0.3, 0.2> color rgb 0.95 } }
plane { z, 5 pigment { checker color rgb 0.2 color rgb 0.9 } }
sphere { <-2, 1, 0>, 1 pigment { color rgbf <1, 1, 1, 1> } finish { phong 1 reflection { 0.02, 1 fresnel } conserve_energy } interior { ior 1.5 } }
box { <-0.7, 0, -0.7>, <0.7, 1.4, 0.7> rotate 30*y pigment { color rgbt <0.8, 1, 0.8, 0.9> } interior { ior 1.33 fade_distance 1 fade_power 2 fade_color <0.2, 0.6, 0.2> } }
sphere { <2, 1, 0>, 1 hollow pigment { color rgbf <0.6, 0.8, 1, 0.9> } interior { ior 2.4 } finish { phong 1 } }
