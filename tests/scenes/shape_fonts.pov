// text with each of POV-Ray's fonts.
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
text { ttf "crystal.ttf" "Crystal" 0.3, 0 pigment { Red } finish { Shiny } translate <-3,2.2,0> }
text { ttf "timrom.ttf" "Times Roman" 0.3, 0 pigment { Blue } finish { Shiny } scale 0.9 translate <-3,1.3,0> }
text { ttf "cyrvetic.ttf" "Cyrvetic" 0.5, <0.1,0,0> pigment { Green } finish { Shiny } translate <-3,0.4,0> }
text { ttf "povlogo.ttf" "P" 0.5, 0 pigment { Red } finish { Shiny } scale 1.6 rotate -20*y translate <1.6,0.2,-0.5> }
