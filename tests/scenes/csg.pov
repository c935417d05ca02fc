// union, merge, intersection, difference and inverse.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -9> look_at <0, 0.8, 0> angle 55 }
light_source { <-5, 9, -7> color rgb 1 }
plane { y, 0 pigment { color rgb <0.7, 0.7, 0.6> } }
union {
  sphere { <-0.3, 0, 0>, 0.6 } sphere { <0.3, 0, 0>, 0.6 }
  pigment { color rgb <0.9, 0.3, 0.2> } translate <-3, 0.6, 0>
}
merge {
  sphere { <-0.3, 0, 0>, 0.6 } sphere { <0.3, 0, 0>, 0.6 }
  pigment { color rgbt <0.3, 0.5, 0.9, 0.6> } translate <-1, 0.6, -1>
}
intersection {
  box { -0.7, 0.7 } sphere { 0, 0.9 }
  pigment { color rgb <0.3, 0.9, 0.4> } rotate 30*y translate <1, 0.7, 0>
}
difference {
  box { -0.7, 0.7 } sphere { <0, 0.7, -0.7>, 0.8 } cylinder { -x, x, 0.3 scale 2 }
  pigment { color rgb <0.9, 0.8, 0.3> } rotate -25*y translate <3, 0.7, 0>
}
intersection {
  plane { y, 2.5 } sphere { <0, 2.5, 1.5>, 1 inverse } sphere { <0, 2.5, 1.5>, 1.3 }
  pigment { color rgb <0.6, 0.4, 0.9> }
}
