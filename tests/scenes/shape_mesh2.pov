// A mesh2 with normals, uv and per-face textures, and a mesh with inside_vector in CSG.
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

mesh2 { vertex_vectors { 5, <-1,0,-1>, <1,0,-1>, <1,0,1>, <-1,0,1>, <0,1.5,0> }
  normal_vectors { 5, <-1,0.5,-1>, <1,0.5,-1>, <1,0.5,1>, <-1,0.5,1>, <0,1,0> }
  texture_list { 2, texture { pigment { Red } } texture { pigment { Blue } } }
  face_indices { 4, <0,1,4>, 0, <1,2,4>, 1, <2,3,4>, 0, <3,0,4>, 1 }
  translate <-1.8,0,0> }
difference {
  mesh { triangle { <-1,0,-1>, <1,0,-1>, <0,1.5,0> } triangle { <1,0,-1>, <0,0,1>, <0,1.5,0> }
         triangle { <0,0,1>, <-1,0,-1>, <0,1.5,0> } triangle { <-1,0,-1>, <1,0,-1>, <0,0,1> } inside_vector y }
  sphere { <0,1,-0.5>, 0.5 }
  pigment { Green } finish { Shiny } translate <1.5,0,0> }
