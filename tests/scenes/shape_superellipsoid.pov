// Superellipsoids: a rounded box, a rounded cylinder, a star.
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

superellipsoid { <0.25, 0.25> pigment { Red } finish { Shiny } scale 0.8 translate <-2.2,0.8,0> }
superellipsoid { <1, 0.2> pigment { Blue } finish { Shiny } rotate 90*x scale 0.8 translate <0,0.8,0> }
superellipsoid { <2.5, 2.5> pigment { Green } finish { Shiny } scale 0.9 translate <2.2,0.9,0> }
