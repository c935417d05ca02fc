// translate, rotate, scale, matrix, transform {} and object {} instancing.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 5, -10> look_at <0, 0.5, 0> angle 50 }
light_source { <-6, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 0.9 color rgb 0.6 } }
#declare Thing = union {
  box { <-0.5, 0, -0.5>, <0.5, 0.3, 0.5> }
  cylinder { <0, 0.3, 0>, <0, 1.2, 0>, 0.15 }
  sphere { <0, 1.2, 0>, 0.3 }
  pigment { color rgb <0.2, 0.5, 0.9> }
}
#declare Tilt = transform { rotate 30*z translate <0, 0.3, 0> }
object { Thing translate <-3, 0, 0> }
object { Thing scale <1, 1.5, 1> rotate 45*y translate <-1, 0, 0> pigment { color rgb <0.9, 0.4, 0.2> } }
object { Thing matrix <1, 0, 0, 0.5, 1, 0, 0, 0, 1, 0, 0, 0> translate <1, 0, 0> }
object { Thing transform Tilt translate <3, 0, 0> }
object { Thing transform { scale 0.5 rotate -90*x } translate <0, 0.5, -2.5> }
