// Iridescence: irid amount and thickness, at normal and grazing light and
// view (spheres), with irid_wavelength left at its default.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2, -9> look_at <0, 0.6, 0> angle 45 }
light_source { <-4, 8, -6> rgb 1 }
light_source { <6, 3, -3> rgb 0.4 }
plane { y, -1 pigment { checker rgb 0.2, rgb 0.6 } finish { irid { 0.4 thickness 0.3 } } }
sphere { <-2.2, 0.2, 0>, 1.1 pigment { rgb 0.5 } finish { ambient 0.05 diffuse 0.8 irid { 0.5 thickness 0.2 } } }
sphere { <0, 0.2, 0>, 1.1 pigment { rgb <0.3, 0.5, 0.7> } finish { diffuse 0.9 irid { 1 thickness 0.9 } phong 0.5 } }
sphere { <2.2, 0.2, 0>, 1.1 pigment { rgb 0.8 } finish { irid { 0.25 thickness 1.7 } } }
box { <-3, 1.6, 1>, <3, 2.8, 1.2> pigment { rgb 0.6 } finish { irid { 0.7 thickness 0.45 } } }
