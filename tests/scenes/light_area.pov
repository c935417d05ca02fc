// Area lights: full grid, adaptive, circular + orient, an area spotlight.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 7, -11> look_at <0, 0.5, 0> angle 55 }
light_source { <-4, 8, -2> color rgb 0.5 area_light <3, 0, 0>, <0, 0, 3>, 5, 5 }
light_source { <4, 8, -2> color rgb 0.4 area_light <2, 0, 0>, <0, 0, 2>, 9, 9 adaptive 1 }
light_source { <0, 6, 4> color rgb 0.4 area_light <2, 0, 0>, <0, 2, 0>, 6, 6 adaptive 0 circular orient }
light_source { <0, 9, -4> color rgb 0.3 area_light <2, 0, 0>, <0, 0, 2>, 4, 4
  spotlight point_at <0, 0, 0> radius 20 falloff 30 }
plane { y, 0 pigment { color rgb 1 } }
sphere { <-2.5, 1, 0>, 1 pigment { color rgb <1, 0.7, 0.6> } }
box { <1.5, 0, -0.7>, <3, 2, 0.7> pigment { color rgb <0.6, 0.8, 1> } }
cylinder { <0, 0, 1.5>, <0, 2.5, 1.5>, 0.3 pigment { color rgb 0.9 } }
