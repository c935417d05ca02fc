// Isosurfaces in a box and a sphere, one open.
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

isosurface { function { x*x + y*y + z*z - 0.8 + 0.2*sin(6*x) } contained_by { box { -1, 1 } } max_gradient 4 pigment { Red } finish { Shiny } translate <-2,1,0> }
isosurface { function { y - 0.3*sin(4*x)*cos(4*z) } contained_by { sphere { 0, 1 } } max_gradient 3 pigment { Blue } finish { Shiny } translate <0.2,1,0> }
isosurface { function { sqrt(x*x+z*z) - 0.5 } contained_by { box { <-1,-1,-1>, <1,1,1> } } open max_gradient 2 pigment { Green } scale 0.7 translate <2.3,0.7,0> }
