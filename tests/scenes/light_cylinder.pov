// Cylinder lights: parallel rays along the axis, bounded by a cylinder of
// `radius` (full) to `falloff` (dark), with tightness; shadows along the
// axis. The shadowless one has no cylinder at all in POV-Ray 3.7.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -6> look_at <0, 0, 0> angle 55 }
light_source { <-1, 6, -1> rgb <1, 0.9, 0.7> cylinder point_at <-1, 0, 0.5> radius 1.2 falloff 1.8 tightness 2 }
light_source { <3, 5, 2> rgb <0.4, 0.6, 1> cylinder point_at <1.5, 0, -0.5> radius 0.6 falloff 1.5 tightness 10 }
light_source { <-5, 3, -5> rgb 0.25 cylinder point_at 0 radius 0.5 falloff 1 shadowless }
light_source { <0, 10, -10> rgb 0.15 }
plane { y, -1 pigment { checker rgb <0.9, 0.9, 0.8>, rgb <0.4, 0.45, 0.5> } }
sphere { <-1, 0, 0.5>, 0.8 pigment { rgb <1, 0.3, 0.2> } finish { phong 0.8 } }
box { <0.8, -1, -1.2>, <2.2, 0.4, 0.2> pigment { rgb <0.3, 0.9, 0.4> } finish { specular 0.5 roughness 0.05 } }
