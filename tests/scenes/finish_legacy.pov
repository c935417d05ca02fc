// POV-Ray 3.0's refraction, ior and caustics inside finish { }, which 3.7
// still applies: ior and caustics set the interior (overriding an
// interior { } given before or after), refraction scales the light seen
// through the surface (0: opaque black; 0.5: darker; shadows unchanged).
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 4, -11> look_at <0, 0.5, 0> angle 50 }
light_source { <4, 10, -6> rgb 1 }
plane { y, -1 pigment { checker rgb <0.9, 0.8, 0.2>, rgb <0.2, 0.3, 0.7> scale 0.7 } }
plane { z, 4 pigment { checker rgb 1, rgb 0.1 scale 0.5 } finish { ambient 0.8 diffuse 0.2 } }
#declare G = pigment { rgbf <1, 1, 1, 0.9> }
sphere { <-4.5, 0.3, 0>, 1 pigment { G } finish { ior 1.5 phong 1 } }
sphere { <-1.5, 0.3, 0>, 1 pigment { G } interior { ior 1.0 } finish { ior 1.33 refraction 1 } }
sphere { <1.5, 0.3, 0>, 1 pigment { G } finish { ior 1.5 refraction 0.5 } }
sphere { <4.5, 0.3, 0>, 1 texture { pigment { rgbt <1, 0.6, 0.6, 0.8> } finish { refraction 0 caustics 1 } } interior { ior 1.2 } }
