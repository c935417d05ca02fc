// A light inside a container of scattering and absorbing media: POV-Ray
// dims the light of a shadow ray only up to the last surface it passes
// through, so the light reaches the floor and the media around it undimmed
// while they share the container with it, and dimmed where the clear
// panel (left half, between the light and the floor) or the container's
// own wall (the second light, outside) lies on the way.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 1, -6> look_at <0, 0, 0> angle 60 }
background { rgb 0 }
light_source { <0, 4, 0> rgb 1 }
light_source { <30, 5, -10> rgb <0.3, 0.5, 1> }
sphere { 0, 10 hollow pigment { rgbt 1 } finish { ambient 0 diffuse 0 }
  interior { media { scattering { 1, 0.03 extinction 1 } absorption <0.05, 0.1, 0.2>
    intervals 2 samples 2 method 3 } } }
box { <-4, 2.9, -4>, <0, 3, 4> hollow pigment { rgbt 1 } finish { ambient 0 diffuse 0 } }
plane { y, -1 pigment { checker rgb 1 rgb 0.5 } finish { ambient 0 diffuse 0.8 } }
