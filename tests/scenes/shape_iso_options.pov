// isosurface options: evaluate, all_intersections under transparency, max_trace, open, max_gradient.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -7> look_at <0, 0.8, 0> angle 45 }
light_source { <-5, 8, -6> color rgb 1 }
light_source { <6, 4, -3> color rgb 0.4 }
background { color rgb <0.2, 0.25, 0.3> }
plane { y, -0.01 pigment { checker color rgb 0.8 color rgb 0.3 } }
#declare Red = pigment { color rgb <0.9, 0.2, 0.1> };
#declare Blue = pigment { color rgb <0.2, 0.4, 0.9> };
#declare Green = pigment { color rgb <0.2, 0.8, 0.3> };
#declare Shiny = finish { phong 0.6 phong_size 40 };
#include "functions.inc"
isosurface { function { f_sphere(x,y,z,0.8) + 0.15*f_noise3d(x*4,y*4,z*4) } contained_by { box { -1, 1 } } evaluate 5, 1.2, 0.95 pigment { Red } finish { Shiny } translate <-2.2,1,0> }
isosurface { function { sqrt(x*x+y*y+z*z) - 0.8 + 0.1*sin(10*y) } contained_by { sphere { 0, 1 } } all_intersections max_gradient 2
  pigment { rgbt <0.2,0.4,0.9,0.6> } translate <0,1,0> }
isosurface { function { abs(x) + abs(y) + abs(z) - 0.9 } contained_by { box { -0.7, 0.7 } } open max_gradient 1.8 pigment { Green } finish { Shiny } rotate 30*y translate <2.1,0.8,0> }
isosurface { function { f_torus(x,y,z,0.6,0.2) } contained_by { box { <-1,-0.3,-1>, <1,0.3,1> } } max_trace 2 threshold 0.02 accuracy 0.0001 max_gradient 1.2
  pigment { rgbt <0.9,0.8,0.2,0.5> } rotate -60*x translate <-0.2,0.4,-1.8> }
