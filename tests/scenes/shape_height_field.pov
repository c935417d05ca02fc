// A smooth function height field and a flat one with water level.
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

height_field { function 40, 40 { 0.5 + 0.4*sin(x*7)*cos(y*5) } smooth pigment { Green } finish { Shiny } translate <-0.5,0,-0.5> scale <2.5,1,2.5> translate <-1.4,0,0> }
height_field { function 20, 20 { x*y } water_level 0.2 pigment { Blue } translate <-0.5,0,-0.5> scale <2,1.2,2> translate <1.5,0,0> }
