// Simulated caustics (interior { caustics P }): a glass sphere, a tilted
// glass slab and a bumpy water sheet brighten the light that passes
// through them where the shadow ray meets the surface nearly head-on.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 5, -7> look_at <0, 0.5, 0> angle 50 }
light_source { <2, 20, -3> color rgb 1.1 }
plane { y, 0 pigment { checker rgb 0.75 rgb 0.55 scale 0.8 } finish { ambient 0.05 diffuse 0.7 } }
sphere { <-1.6, 1.1, 0>, 0.9
  pigment { rgbf <0.9, 1, 0.9, 0.9> }
  finish { ambient 0 diffuse 0 phong 0.6 }
  interior { ior 1.5 caustics 0.6 }
}
box { <-0.7, -0.06, -0.7>, <0.7, 0.06, 0.7> rotate z*25 translate <1.5, 1.4, 0.2>
  pigment { rgbt <1, 0.9, 0.7, 0.85> }
  interior { ior 1.3 caustics 1.5 }
}
disc { <0, 2.2, -1.8>, y, 1.1
  pigment { rgbf <0.8, 0.9, 1, 0.95> }
  normal { bumps 0.6 scale 0.25 }
  finish { ambient 0 diffuse 0 }
  interior { caustics 1.0 }
  no_image
}
