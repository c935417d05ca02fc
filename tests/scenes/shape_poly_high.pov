// cubic, quartic and higher-order poly with sturm.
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
// cubic: x³ + y³ + z³ - 1... clipped: the Fermat cubic
cubic { <1,0,0,0,0,0,0,0,0,0, 1,0,0,0,0,0,1,0,0,-0.5> clipped_by { sphere { 0, 1.1 } } pigment { Red } finish { Shiny } translate <-2.4,1.1,0> }
// quartic: the "Steiner"-like shape from shapesq.inc, a torus here (R=0.8, r=0.3)
quartic { <1,0,0,0,2,0,0,2,0,-1.46, 0,0,0,0,0,0,0,0,0,0, 1,0,0,2,0,1.1,0,0,0,0, 1,0,-1.46,0,0.2401> sturm pigment { Blue } finish { Shiny } rotate 70*x translate <-0.6,1,0> }
// poly order 5 with sturm: x⁵ + y⁴ + z⁴ - 0.3 < 0, clipped
poly { 5, <1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0,-0.3> sturm
  clipped_by { box { -1, 1 } } pigment { Green } finish { Shiny } translate <1.2,1,0> }
// polynomial order 8: x⁸ + y⁸ + z⁸ - 0.5 with sturm
polynomial { 8, xyz(8,0,0):1, xyz(0,8,0):1, xyz(0,0,8):1, xyz(0,0,0):-0.5 sturm
  pigment { Red } finish { Shiny } scale 0.6 rotate 30*y translate <2.9,0.8,0> }
