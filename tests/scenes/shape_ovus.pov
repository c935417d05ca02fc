// ovus at several radius ratios (the pointed end on top or bottom, and the
// sphere it becomes at Top >= 2 Bottom), and cut by a box through CSG.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2.5, -9> look_at <0, 0.9, 0> angle 45 }
light_source { <-5, 8, -6> color rgb 1 }
light_source { <6, 4, -3> color rgb 0.4 }
background { color rgb <0.2, 0.25, 0.3> }
plane { y, -1 pigment { checker color rgb 0.8 color rgb 0.3 } }
#declare Shiny = finish { phong 0.6 phong_size 40 };
ovus { 1, 0.35 pigment { rgb <0.9, 0.2, 0.1> } finish { Shiny } translate -3*x }
ovus { 0.7, 1.1 pigment { rgb <0.2, 0.4, 0.9> } finish { Shiny } translate <-1, -0.3, 0> }
ovus { 0.5, 1.2 pigment { rgb <0.2, 0.8, 0.3> } finish { Shiny } translate <1, -0.5, 1> }
difference {
  ovus { 1, 0.8 rotate 30*z }
  box { <0, -2, -2>, <2, 2, 0> }
  pigment { rgb <0.9, 0.8, 0.2> } finish { Shiny } translate <3, 0, 0>
}
