// A parametric torus (x and y stand for u and v in the functions).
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

parametric { function { (1 + 0.35*cos(y))*cos(x) } function { 0.35*sin(y) } function { (1 + 0.35*cos(y))*sin(x) }
  <0, 0>, <2*pi, 2*pi> contained_by { box { -2, 2 } } accuracy 0.001 precompute 10 x,y,z
  pigment { Red } finish { Shiny } rotate -30*x translate <0,1,0> }
