// uv_mapping: pigments in the uv space of a plane, sphere, box and torus
// (pigment and texture level), unmoved by the objects' transforms.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2, -6> look_at <0, 0.3, 0> angle 50 }
light_source { <-5, 8, -6> rgb 1 }
plane { y, -1 pigment { uv_mapping checker rgb 0.2, rgb 0.8 scale 0.5 } }
sphere { <-1.6, 0.2, 0>, 1 pigment { uv_mapping checker rgb <1,0,0>, rgb 1 scale <0.1, 0.2, 1> } rotate y*40 }
box { <-0.7,-0.7,-0.7>, <0.7,0.7,0.7> texture { uv_mapping pigment { gradient x color_map { [0 rgb <0,0,1>] [1 rgb <1,1,0>] } scale 0.25 } } rotate <20, 30, 0> translate <0.6, 0.1, 0> }
torus { 0.7, 0.3 pigment { uv_mapping checker rgb <0,0.6,0>, rgb 1 scale <0.125, 0.25, 1> } rotate x*-50 translate <2.2, 0.2, 0> }
