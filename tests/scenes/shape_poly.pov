// Polynomial surfaces: quadric, cubic, quartic and poly, clipped.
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

#include "shapes.inc"
#include "shapesq.inc"
quadric { <1,1,1>, <0,0,0>, <0,0,0>, -0.8 pigment { Red } finish { Shiny } translate <-2.4,1,0> }
object { Monkey_Saddle clipped_by { box { -1, 1 } } bounded_by { clipped_by } pigment { Blue } scale 0.7 translate <-0.8,1,0> }
object { Piriform sturm rotate -90*z clipped_by { box { -2, 2 } } pigment { Green } scale 1.2 translate <0.8,1,0> }
poly { 4, <1,0,0,0,0,0,0,0,0,-0.4, 0,0,0,0,0,0,0,0,0,0, 1,0,0,0,0,0,0,0,0,0, 0,0,0,1,-0.2> clipped_by { sphere { 0, 2 } } pigment { Red } translate <2.4,1,0> }
