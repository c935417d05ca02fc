// Fog turbulence: a constant fog (left half of the view) and a ground fog
// stirred with uneven turbulence amounts, turb_depth and octaves, over two
// checkered walls; the turbulence thins each ray's optical depth by a
// factor read at the ray's midpoint (docs/atmosphere.md).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -10> look_at <0, 1.5, 0> angle 60 }
light_source { <10, 30, -20> rgb 1 }
plane { y, 0 pigment { checker rgb <1, 0.9, 0.3> rgb <0.2, 0.6, 0.2> scale 2 } hollow }
plane { -z, -30 pigment { checker rgb <0.9, 0.3, 0.3> rgb 1 scale 3 } hollow }
fog { distance 25 color rgb <0.5, 0.6, 0.8> turbulence <0.3, 0.8, 0.5> turb_depth 0.8 octaves 4 omega 0.6 lambda 2.5 }
fog { fog_type 2 distance 6 color rgbf <1, 0.9, 0.8, 0.3> fog_offset 0.5 fog_alt 1.5
      turbulence 0.7 turb_depth 0.4 up <0.1, 1, 0> }
