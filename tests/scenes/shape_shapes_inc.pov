// shapes.inc and shapes2.inc objects.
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
#include "shapes2.inc"
object { Tetrahedron pigment { Red } finish { Shiny } scale 0.5 translate <-3,0.5,0> }
object { Octahedron pigment { Blue } finish { Shiny } scale 0.5 translate <-1.8,0.5,0> }
object { Dodecahedron pigment { Green } finish { Shiny } scale 0.5 translate <-0.6,0.5,0> }
object { Icosahedron pigment { Red } finish { Shiny } scale 0.5 translate <0.6,0.5,0> }
object { HalfCone_Y pigment { Blue } finish { Shiny } scale 0.5 translate <1.8,0.5,0> }
object { Hexagon pigment { Green } finish { Shiny } scale 0.4 translate <3,0.4,0> }
object { Rhomboid pigment { Red } finish { Shiny } scale 0.4 translate <-2.4,0.4,-1.5> }
object { Pyramid2 pigment { Blue } finish { Shiny } scale 0.5 translate <-1,0.5,-1.5> }
object { Round_Box(<-0.5,0,-0.5>, <0.5,0.8,0.5>, 0.15, 1) pigment { Green } finish { Shiny } translate <0.3,0,-1.6> }
object { Wire_Box(<-0.4,0,-0.4>, <0.4,0.8,0.4>, 0.05, 0) pigment { Red } finish { Shiny } translate <1.6,0,-1.6> }
object { Round_Cylinder(<0,0,0>, <0,0.8,0>, 0.4, 0.1, 1) pigment { Blue } finish { Shiny } translate <2.8,0,-1.4> }
object { Supertorus(0.5, 0.18, 0.5, 2, 0.001, 3) pigment { Green } finish { Shiny } rotate 30*x translate <-1.5,1.8,1> }
object { Wedge(120) pigment { Red } scale <0.5,1,0.5> clipped_by { box { <-1,0,-1>, <1,0.6,1> } } translate <1.6,1.3,1.5> }
object { Spheroid(<0,1.8,1>, <0.6,0.3,0.4>) pigment { Blue } finish { Shiny } translate <0.3,0,0> }
