// Sphere sweeps: linear, b_spline, cubic_spline.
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

sphere_sweep { linear_spline 4, <-3,0.3,0>, 0.3, <-2,1.5,0>, 0.1, <-1.5,0.5,-1>, 0.4, <-1,1.8,0>, 0.2 pigment { Red } finish { Shiny } }
sphere_sweep { b_spline 6, <-0.5,0,0>, 0.2, <0,0.5,0>, 0.2, <0.5,2,-0.5>, 0.3, <1,0.5,0>, 0.2, <1.2,1.5,-1>, 0.1, <1.5,2,0>, 0.3 pigment { Blue } finish { Shiny } }
sphere_sweep { cubic_spline 5, <1.5,0,0>, 0.2, <2,0.4,0>, 0.2, <2.5,1.8,0>, 0.35, <3,0.5,-0.5>, 0.15, <3.2,2,0>, 0.2 pigment { Green } finish { Shiny } }
