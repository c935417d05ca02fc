// crand graininess: a random darkening of the diffuse light (POV-Ray's is
// truly random, so the comparison tolerates noise).
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2, -7> look_at <0, 0.5, 0> angle 45 }
light_source { <-4, 8, -6> rgb 1 }
plane { y, -1 pigment { rgb 0.7 } finish { crand 0.08 } }
sphere { <-1.3, 0.3, 0>, 1.2 pigment { rgb <0.9, 0.4, 0.2> } finish { crand 0.05 diffuse 0.8 } }
sphere { <1.3, 0.3, 0>, 1.2 pigment { rgb <0.2, 0.5, 0.9> } finish { crand 0.15 phong 0.6 } }
