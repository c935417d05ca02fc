// Emission media in hollow transparent containers: a sphere seen from
// outside, a box the camera looks through, and a CSG shell.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 1.5, -6> look_at <0, 0.5, 0> angle 55 }
background { rgb <0.05, 0.05, 0.15> }
light_source { <5, 10, -5> rgb 1 }
plane { y, -1 pigment { checker rgb 0.8 rgb 0.2 } }
sphere { <-1.6, 0.3, 0>, 1 pigment { rgbt 1 } hollow no_shadow
  interior { media { emission <1, 0.5, 0.2> } } }
box { <0.4, -0.99, -0.8>, <2.4, 1.5, 0.8> pigment { rgbt 1 } hollow no_shadow
  interior { media { emission <0.1, 0.3, 0.6> } } }
difference { sphere { <0, 2.4, 1>, 0.7 } sphere { <0, 2.4, 1>, 0.55 }
  pigment { rgbt 1 } hollow no_shadow
  interior { media { emission 0.8 } media { emission <0.4, 0, 0> } } }
