// uv_mapping on patterned textures: a checker of textures (texture
// level), a gradient texture_map whose entries carry their own pigments
// and a material_map-free pigment_map, on a sphere, a box and a torus that
// are moved after their textures (the object's transforms do not move uv
// textures).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -7> look_at <0, 0.5, 0> angle 50 }
light_source { <-5, 10, -10> rgb 1 }
plane { y, -1 pigment { rgb 0.8 } }
sphere { 0, 1
  texture { uv_mapping checker
    texture { pigment { rgb <1, 0.2, 0.1> } finish { phong 0.6 } }
    texture { pigment { rgb <0.1, 0.3, 1> } }
    scale <1/8, 1/4, 1> }
  rotate 30*y translate <-2, 0.2, 0> }
box { -0.8, 0.8
  texture { uv_mapping gradient x
    texture_map {
      [0.0 pigment { rgb <1, 1, 0.2> }]
      [0.5 pigment { checker rgb 0 rgb 1 scale 0.05 }]
      [1.0 pigment { rgb <0.2, 0.8, 0.3> }]
    }
    scale 0.25 }
  rotate <10, -25, 0> translate <0, 0, 0.3> }
torus { 0.7, 0.3
  texture { uv_mapping pigment { radial frequency 6
    pigment_map { [0.5 rgb <1, 0.5, 0>] [0.5 rgb <0.4, 0, 0.6>] } rotate 90*x } }
  rotate -60*x translate <2, 0.2, 0> }
