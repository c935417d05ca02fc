// ambient, diffuse, brilliance, phong, specular, roughness, emission.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb <0.8, 0.8, 1> }
camera { location <0, 3, -10> look_at <0, 1, 0> angle 45 }
light_source { <-6, 8, -8> color rgb 1 }
plane { y, 0 pigment { color rgb 0.6 } finish { ambient 0.2 diffuse 0.5 } }
#declare C = color rgb <0.8, 0.5, 0.3>;
sphere { <-3, 1, 0>, 0.9 pigment { C } finish { ambient 0.4 diffuse 0.3 } }
sphere { <-1, 1, 0>, 0.9 pigment { C } finish { brilliance 5 diffuse 0.9 } }
sphere { <1, 1, 0>, 0.9 pigment { C } finish { specular 0.8 roughness 0.005 } }
sphere { <3, 1, 0>, 0.9 pigment { C } finish { emission 0.6 diffuse 0.2 phong 0.5 phong_size 10 } }
