// Fog and solid objects: no fog inside a glass sphere that is not hollow
// (left), fog inside the hollow one (right), and a light with
// media_attenuation dimmed by the fog outside solids only (the shadows).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -14> look_at <0, 1.5, 0> angle 50 }
fog { color rgb <0.6, 0.65, 0.7> distance 12 }
plane { y, 0 pigment { checker rgb <1, 0.9, 0.3> rgb <0.2, 0.6, 0.2> scale 2 } hollow }
plane { -z, -8 pigment { checker rgb <0.9, 0.3, 0.3> rgb 1 scale 2 } hollow }
sphere { <-2.5, 2, 0>, 2 pigment { rgbt <1, 1, 1, 0.9> } finish { phong 1 } interior { ior 1.05 } }
sphere { <2.5, 2, 0>, 2 pigment { rgbt <1, 1, 1, 0.9> } finish { phong 1 } interior { ior 1.05 } hollow }
light_source { <10, 30, -20> rgb 2 media_attenuation on }
