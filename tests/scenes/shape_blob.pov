// Blobs of spheres and cylinders with negative strength and transforms.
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

blob { threshold 0.6
  sphere { <0,0,0>, 1, 1 }
  sphere { <0.9,0.3,0>, 0.8, 1 }
  sphere { <0.3,1,0>, 0.6, -1 }
  cylinder { <-1.6,0,0>, <-1.6,1.5,0.5>, 0.6, 1.5 }
  sphere { <1.8,0,0>, 1, 1 scale <1,0.4,1> }
  pigment { Red } finish { Shiny } translate <0,0.7,0> }
