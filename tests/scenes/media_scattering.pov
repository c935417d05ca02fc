// Isotropic scattering media lit by a point light, with extinction and a
// spherical density; the containers shadow the floor.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 1.5, -6> look_at <0, 0.2, 0> angle 55 }
background { rgb <0.05, 0.05, 0.1> }
light_source { <4, 8, -3> rgb 1.5 }
plane { y, -1 pigment { rgb 0.6 } }
sphere { <-1.3, 0.2, 0>, 1 pigment { rgbt 1 } hollow
  interior { media { scattering { 1, 0.6 } } } }
sphere { 0, 1 pigment { rgbt 1 } hollow translate <1.3, 0.2, 0>
  interior { media { scattering { 1, <0.9, 0.7, 0.4> extinction 0.5 } samples 4
    density { spherical color_map { [0 rgb 0] [1 rgb 1] } translate <1.3, 0.2, 0> } } } }
