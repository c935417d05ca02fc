// mesh { } with per-triangle textures, smooth triangles and an inside_vector cut by CSG.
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
#declare TRed = texture { pigment { Red } finish { Shiny } };
#declare TBlue = texture { pigment { Blue } };
#declare TGreen = texture { pigment { Green } };
mesh {
  triangle { <-1,0,-1>, <1,0,-1>, <0,1.5,0> texture { TRed } }
  smooth_triangle { <1,0,-1>, <1,0.3,-1>, <0,0,1>, <0,0.3,1>, <0,1.5,0>, <0,1,0> texture { TBlue } }
  triangle { <0,0,1>, <-1,0,-1>, <0,1.5,0> }
  triangle { <-1,0,-1>, <1,0,-1>, <0,0,1> }
  pigment { Green }
  translate <-1.8,0,0>
}
intersection {
  mesh {
    triangle { <-1,0,-1>, <1,0,-1>, <0,1.5,0> } triangle { <1,0,-1>, <0,0,1>, <0,1.5,0> }
    triangle { <0,0,1>, <-1,0,-1>, <0,1.5,0> } triangle { <-1,0,-1>, <1,0,-1>, <0,0,1> }
    inside_vector <0.1, 1, 0.2>
  }
  sphere { <0,0.5,-0.2>, 0.9 }
  pigment { Red } finish { Shiny } translate <0.6,0,0>
}
#declare M = mesh {
  triangle { <0,0,0>, <1,0,0>, <0,1,0> texture { TBlue } }
  triangle { <1,0,0>, <1,1,0>, <0,1,0> texture { TGreen } }
}
object { M rotate -30*y translate <2,0.2,-0.5> }
object { M scale 0.6 rotate <20,30,0> translate <2.2,1.4,0> }
