// julia_fractal: quaternion cube, and slices of quaternion and hypercomplex sqr.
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
julia_fractal { <0.33,0.54,0.52,0.32> quaternion cube max_iteration 7 precision 20 pigment { Red } finish { Shiny } translate <-2.2,1,0> }
julia_fractal { <-0.4,0.1,0.1,0.0> hypercomplex sqr max_iteration 6 precision 20 slice <0.2,0,0.1,1>, 0.1 pigment { Blue } finish { Shiny } translate <0,1,0> }
julia_fractal { <-0.745,0.113,0.05,0.01> quaternion sqr max_iteration 8 precision 15 slice <0,0.3,0,1>, 0.2 pigment { Green } finish { Shiny } translate <2.2,1,0> }
