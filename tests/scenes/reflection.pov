// Mirrors, variable and fresnel reflection, metallic reflection.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 6 }
camera { location <0, 3, -8> look_at <0, 1, 0> }
light_source { <-5, 8, -6> color rgb 1 }
background { color rgb <0.3, 0.5, 0.8> }
plane { y, 0 pigment { checker color rgb 0.9 color rgb 0.1 } finish { reflection { 0.0, 0.6 falloff 2 } } }
sphere { <-2.2, 1, 0>, 1 pigment { color rgb 0.1 } finish { reflection 1 ambient 0 diffuse 0 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <0.2, 0.3, 0.9> } finish { reflection { 0.1, 1 fresnel } phong 1 } interior { ior 1.5 } }
sphere { <2.2, 1, 0>, 1 pigment { color rgb <0.9, 0.7, 0.2> } finish { reflection { 0.8 metallic 1 } diffuse 0.2 ambient 0.05 phong 0.8 metallic } }
