// Image height fields: png with smooth, a palette gif-like png with water_level, in CSG.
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
height_field { png "plasma3.png" smooth pigment { Green } finish { Shiny } translate <-0.5,0,-0.5> scale <2.4,0.8,2.4> translate <-1.4,0,0> }
height_field { png "Mount1.png" water_level 0.25 pigment { Blue } finish { Shiny } translate <-0.5,0,-0.5> scale <2.2,1,2.2> rotate 30*y translate <1.4,0,0.3> }
intersection {
  height_field { png "plasma2.png" translate <-0.5,0,-0.5> }
  sphere { <0, 0.45, 0>, 0.45 }
  pigment { Red } finish { Shiny } scale 1.6 translate <0,0,-1.8>
}
