// warp { planar N, D }: the pattern of one plane extruded along z, for
// axis and oblique normals (POV-Ray's map is linear, not a rotation).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -7> look_at <0, 0.3, 0> angle 50 }
light_source { <-3, 8, -6> rgb 1 }
#declare Pat = pigment { agate color_map { [0 rgb <0.1, 0.2, 0.6>] [0.5 rgb <1, 0.9, 0.6>] [1 rgb <0.6, 0.1, 0.1>] } scale 0.7 }
box { <-3.2, -1, -1>, <-1.2, 1, 1> pigment { Pat warp { planar } } }
box { <-1, -1, -1>, <1, 1, 1> pigment { Pat warp { planar y, 0.3 } } rotate y*30 }
box { <1.2, -1, -1>, <3.2, 1, 1> pigment { Pat warp { planar <1, 2, 3>, -0.5 } scale 0.8 } }
plane { y, -1 pigment { Pat warp { planar x, 0 } rotate -90*x } }
