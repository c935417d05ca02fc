// Open cylinders and cones, triangles, smooth triangles and polygons.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -8> look_at <0, 1, 0> }
light_source { <-4, 8, -6> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.5 scale 0.5 } }
cylinder { <-2.5, 0, 0>, <-2.5, 2, 0>, 0.7 open pigment { color rgb <0.9, 0.5, 0.2> } }
cone { <0, 0, 1>, 0.9, <0, 1.8, 1>, 0.3 open pigment { color rgb <0.3, 0.7, 0.9> } }
triangle { <1.5, 0, -1>, <3.5, 0, 0>, <2.5, 2.2, 0> pigment { color rgb <0.8, 0.8, 0.2> } }
smooth_triangle { <-1.5, 0.2, -2>, <-0.6, 0, -1>, <0.5, 0.2, -2>, <0.6, 0, -1>, <-0.5, 1.8, -2>, <0, 0.6, -1>
  pigment { color rgb <0.2, 0.9, 0.4> } finish { phong 0.9 } }
polygon { 10, <-1, 0>, <1, 0>, <1, 1>, <-1, 1>, <-1, 0>, <-0.5, 0.25>, <0.5, 0.25>, <0.5, 0.75>, <-0.5, 0.75>, <-0.5, 0.25>
  rotate -20*y translate <-0.2, 2.2, 1.5> pigment { color rgb <0.9, 0.2, 0.3> } }
