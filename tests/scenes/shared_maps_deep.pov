// Declared maps that use the level below twice, moved at every level:
// 2^40 paths through 40 pigment maps (a turn on one path) and 40 normal
// maps, 2^10 through 10 texture maps (POV-Ray copies declared textures),
// and a chain of 2000 moved levels under the floor (issue #3).
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 1.6, -5.5> look_at <0, 0.2, 0> angle 55 }
light_source { <6, 9, -7> rgb 1 }

#declare P = pigment { gradient x color_map { [0 rgb <1, 0.35, 0.1>] [1 rgb <0.1, 0.45, 1>] } scale 0.35 }
#for (I, 1, 40)
  #declare P = pigment { checker pigment { P } pigment { P rotate 90*z } scale 1.02 rotate 3*y }
#end

#declare N = normal { bumps 0.8 scale 0.12 }
#for (I, 1, 40)
  #declare N = normal { checker normal { N } normal { N } scale 1.01 rotate 5*y }
#end

#declare T = texture { pigment { gradient x color_map { [0 rgb <1, 0.8, 0.3>] [1 rgb <0.3, 0.5, 1>] } scale 0.3 } finish { phong 0.6 } }
#for (I, 1, 10)
  #declare T = texture { checker texture { T } texture { T translate 0.25*x } scale 1.06 }
#end

#declare Q = pigment { rgb 0.9 }
#for (I, 1, 2000)
  #declare Q = pigment { checker pigment { Q } pigment { rgb <0.2, 0.3, 0.5> } scale 1.001 rotate 0.05*y }
#end

sphere { <-2.1, 0.4, 0>, 0.95 pigment { P } rotate 10*x }
sphere { <0, 0.4, 0>, 0.95 pigment { rgb 0.9 } normal { N } }
sphere { <2.1, 0.4, 0>, 0.95 texture { T scale 0.4 } translate 0.05*y }
plane { y, -0.6 pigment { Q scale 0.5 } }
