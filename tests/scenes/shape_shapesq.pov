// shapesq.inc quartics and cubics, clipped.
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
#declare Clip = box { -1, 1 };
object { Bicorn clipped_by { Clip } pigment { Red } finish { Shiny } scale 0.6 translate <-3,0.8,0> }
object { Cubic_Saddle_1 clipped_by { Clip } pigment { Blue } finish { Shiny } scale 0.6 translate <-1.6,0.8,0> }
object { Glob_5 clipped_by { Clip } pigment { Green } finish { Shiny } scale 0.6 translate <-0.2,0.8,0> }
object { Twin_Glob clipped_by { Clip } pigment { Red } finish { Shiny } scale 0.6 translate <1.2,0.8,0> }
object { Lemniscate clipped_by { Clip } pigment { Blue } finish { Shiny } scale 0.6 translate <2.6,0.8,0> }
object { Quartic_Paraboloid clipped_by { Clip } pigment { Green } finish { Shiny } scale 0.5 translate <-2.2,0.8,-1.5> }
object { Steiner_Surface clipped_by { Clip } pigment { Red } finish { Shiny } scale 0.8 translate <-0.6,0.8,-1.5> }
object { Witch_Hat clipped_by { Clip } pigment { Blue } finish { Shiny } scale 0.5 translate <0.9,0.8,-1.5> }
object { Torus_40_12 sturm clipped_by { box { -10, 10 } } pigment { Green } finish { Shiny } scale 0.07 rotate -60*x translate <2.4,0.8,-1.5> }
object { Helix pigment { Red } scale 0.6 translate <0.2,1.8,1.5> }
