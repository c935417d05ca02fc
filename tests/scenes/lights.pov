// spotlight, parallel light, fading and shadowless lights, coloured lights.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 6, -10> look_at <0, 0, 0> angle 55 }
light_source { <-3, 6, -1> color rgb <1, 0.9, 0.6> spotlight point_at <-3, 0, 0> radius 15 falloff 25 tightness 10 }
light_source { <3, 6, -1> color rgb <0.6, 0.8, 1> spotlight point_at <3, 0, 0> radius 10 falloff 12 }
light_source { <0, 10, -10> color rgb 0.3 parallel point_at <0, 0, 0> }
light_source { <0, 1.5, -3> color rgb <1, 0.3, 0.3> fade_distance 1.5 fade_power 2 }
light_source { <0, 8, 5> color rgb 0.2 shadowless }
plane { y, 0 pigment { color rgb 1 } }
sphere { <-3, 1, 0>, 1 pigment { color rgb 1 } }
sphere { <3, 1, 0>, 1 pigment { color rgb 1 } }
box { <-0.5, 0, -0.5>, <0.5, 1, 0.5> pigment { color rgb <0.8, 0.8, 0.3> } }
