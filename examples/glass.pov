// strahl's bundled example: a glass sphere, a mirror and a checkered floor.
// strahl +Iexamples/glass.pov +Oglass.png
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 8 }
camera { location <0, 2.2, -6.5> look_at <0, 0.9, 0> angle 50 }
light_source { <-6, 9, -7> color rgb 1 }
light_source { <5, 6, -3> color rgb 0.35 shadowless }
background { color rgb <0.55, 0.7, 0.9> }
plane { y, 0
  pigment { checker color rgb <0.95, 0.95, 0.9> color rgb <0.15, 0.2, 0.35> }
  finish { reflection { 0.02, 0.25 } }
}
sphere { <0, 1, 0>, 1
  pigment { color rgbf <1, 1, 1, 0.95> }
  finish { phong 1 phong_size 120 reflection { 0.02, 1 fresnel } conserve_energy }
  interior { ior 1.5 }
}
sphere { <-2.3, 0.7, 1.2>, 0.7
  pigment { color rgb 0.05 }
  finish { reflection 0.9 ambient 0 diffuse 0.1 }
}
difference {
  box { <-0.6, 0, -0.6>, <0.6, 1.2, 0.6> }
  sphere { <0, 1.2, 0>, 0.55 }
  rotate 25*y translate <2.4, 0, 0.8>
  pigment { color rgb <0.9, 0.45, 0.15> }
  finish { phong 0.6 }
}
torus { 0.5, 0.15 rotate 90*x translate <1.0, 0.65, -1.6> pigment { color rgb <0.25, 0.75, 0.35> } finish { specular 0.7 roughness 0.01 } }
