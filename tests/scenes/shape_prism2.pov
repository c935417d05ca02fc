// Prisms: conic_sweep with each spline, open ones, and CSG on them.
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
prism { linear_spline conic_sweep 0.4, 1, 5, <-1,-1>, <1,-1>, <1,1>, <-1,1>, <-1,-1> pigment { Red } finish { Shiny } rotate 180*x translate <-2.6,1,-1> }
prism { quadratic_spline conic_sweep 0.3, 1, 6, <1,-1>, <0,-1>, <1,0>, <0,1>, <-1,0>, <0,-1> pigment { Blue } finish { Shiny } rotate 180*x translate <-0.8,1.1,-1> }
prism { cubic_spline conic_sweep 0.2, 1, 7, <-1,1>, <0,-1>, <1,0>, <0,1>, <-1,0>, <0,-1>, <1,0> pigment { Green } finish { Shiny } rotate 180*x scale 1.2 translate <1,1.2,-1> }
prism { cubic_spline 0, 0.8, 7, <-1,1>, <0,-1>, <1,0>, <0,1>, <-1,0>, <0,-1>, <1,0> open pigment { Red } translate <2.7,0,-0.5> }
prism { bezier_spline 0, 1.5, 8, <-1,0>, <-1,1>, <1,1>, <1,0>, <1,0>, <1,-1>, <-1,-1>, <-1,0> open pigment { Blue } scale 0.6 translate <-1.5,0,1.5> }
difference {
  prism { linear_spline 0, 1.2, 4, <-1,-0.8>, <1,-0.8>, <0,1>, <-1,-0.8> }
  cylinder { <0,0.6,-2>, <0,0.6,2>, 0.35 }
  pigment { Green } finish { Shiny } translate <0.8,0,1.5>
}
