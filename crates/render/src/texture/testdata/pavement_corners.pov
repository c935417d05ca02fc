#version 3.7;
global_settings { assumed_gamma 1 }
// pavement corners: triangles, squares and hexagons, every number_of_tiles
// and pattern, each with eight exterior/interior/form triples (through a
// 0-to-1 grey ramp) at 16 random points per layout, x and z in -6..6:
// per line sides, tiles, pattern, x, z, then the values for the triples
// in the order of Shapes.
#declare Counts = array[3][7] { {0, 1, 1, 1, 3, 4, 12}, {0, 1, 1, 2, 5, 12, 35}, {0, 1, 1, 3, 7, 22, 0} }
#declare Sides = array[3] {3, 4, 6}
#declare Shapes = array[8][3] { {1, 1, 1}, {2, 2, 2}, {1, 2, 3}, {2, 1, 3}, {1, 0, 2}, {2, 1, 0}, {0, 2, 1}, {1, 2, 2} }
#declare R = seed(11);
#fopen O "pavement_corners.txt" write
#for (S, 0, 2)
#for (T, 1, 6)
#for (P, 1, Counts[S][T])
#declare F = array[8]
#for (C, 0, 7)
#declare F[C] = function { pigment { pavement number_of_sides Sides[S] number_of_tiles T pattern P
  exterior Shapes[C][0] interior Shapes[C][1] form Shapes[C][2] color_map { [0 rgb 0] [1 rgb 1] } } }
#end
#for (I, 0, 15)
#declare Q = <rand(R)*12-6, 0, rand(R)*12-6>;
#write(O, Sides[S], " ", T, " ", P, " ", str(Q.x,0,10), " ", str(Q.z,0,10))
#for (C, 0, 7)
#write(O, " ", str(F[C](Q.x,Q.y,Q.z).red,0,7))
#end
#write(O, "\n")
#end
#end
#end
#end
#fclose O
