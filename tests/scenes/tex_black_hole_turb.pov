// Repeated black holes moved by turbulence (each cell's hole by its own
// fixed random amount) on a checker viewed head-on with ambient 1. The
// lower half's turbulence also moves the holes off the plane (along z,
// which does not repeat), so their cuts through it are smaller.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#default { finish { ambient 1 diffuse 0 } }
box { <-2, 0, 0>, <2, 1.5, 1>
  pigment { checker rgb <0, 0, 0.3> rgb 1 scale 0.1
    warp { black_hole <0.35, 0.3, 0>, 0.3 strength 1.5 repeat <0.9, 0.75, 0> turbulence <0.2, 0.15, 0> } } }
box { <-2, -1.5, 0>, <2, 0, 1>
  pigment { checker rgb <0.3, 0, 0> rgb 1 scale 0.1
    warp { black_hole <0.4, 0.4, 0>, 0.35 strength 1 falloff 1 inverse repeat <1, 1, 0> turbulence <0.2, 0.2, 0.3> } } }
