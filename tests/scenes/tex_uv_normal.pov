// uv-mapped normals, `normal { uv_mapping ... }`, on a sphere, a box and
// a torus moved after their textures. The vector a uv normal adds is
// taken in uv space and added to the world normal as it is (measured), so
// the gradient normal tilts every face of the box the same way; the
// sphere's gradient steps at every eighth of u, the torus has bumps in uv
// space.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -7> look_at <0, 0.5, 0> angle 50 }
light_source { <-5, 10, -10> rgb 1 }
light_source { <6, 4, -6> rgb 0.4 }
plane { y, -1 pigment { rgb 0.8 } }
sphere { 0, 1
  texture { pigment { rgb <1, 0.6, 0.3> }
    normal { uv_mapping gradient x 2 scale <1/8, 1, 1> }
    finish { phong 0.6 } }
  rotate 30*y translate <-2, 0.2, 0> }
box { -0.8, 0.8
  texture { pigment { rgb <0.4, 0.9, 0.5> }
    normal { uv_mapping gradient y 1 scale 0.3 }
    finish { specular 0.5 } }
  rotate <10, -25, 0> translate <0, 0, 0.3> }
torus { 0.7, 0.3
  texture { pigment { rgb <0.6, 0.6, 1> }
    normal { uv_mapping bumps 0.8 scale 0.05 } }
  rotate -60*x translate <2, 0.2, 0> }
