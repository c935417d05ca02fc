// polynomial { } with xyz() terms in any order: the manual's torus, a
// quadric and a sextic, against the same shapes as poly.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -9> look_at <0, 0.5, 0> angle 45 }
light_source { <-5, 8, -6> color rgb 1 }
light_source { <6, 4, -3> color rgb 0.4 }
background { color rgb <0.2, 0.25, 0.3> }
plane { y, -1 pigment { checker color rgb 0.8 color rgb 0.3 } }
#declare Shiny = finish { phong 0.6 phong_size 40 };
// Torus with major radius sqrt(40), minor sqrt(12), scaled down.
polynomial { 4,
  xyz(0,0,0):784, xyz(4,0,0):1, xyz(2,2,0):2, xyz(2,0,2):2, xyz(2,0,0):-104,
  xyz(0,4,0):1, xyz(0,2,2):2, xyz(0,2,0):56, xyz(0,0,4):1, xyz(0,0,2):-104
  sturm
  bounded_by { box { <-10, -4, -10>, <10, 4, 10> } }
  pigment { rgb <0.9, 0.2, 0.1> } finish { Shiny }
  scale 0.25 rotate -20*x translate <-2.2, 0.3, 0>
}
// An ellipsoid: x² + 2y² + z² - 1, with an unused repeated term overwritten.
polynomial { 2, xyz(0,2,0):5, xyz(2,0,0):1, xyz(0,0,2):1, xyz(0,0,0):-1, xyz(0,2,0):2
  pigment { rgb <0.2, 0.4, 0.9> } finish { Shiny } translate <0.3, 0.2, 0>
}
// A sextic blob-like surface: x⁶ + y⁶ + z⁶ - 1 < 0, cut by a plane.
intersection {
  polynomial { 6, xyz(6,0,0):1, xyz(0,6,0):1, xyz(0,0,6):1, xyz(0,0,0):-1 }
  plane { <1, 1, -1>, 0.6 }
  pigment { rgb <0.2, 0.8, 0.3> } finish { Shiny } scale 0.9 rotate 25*y translate <2.4, 0.2, 0>
}
