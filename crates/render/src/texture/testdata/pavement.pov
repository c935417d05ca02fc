#version 3.7;
global_settings { assumed_gamma 1 }
// pavement with triangles, squares and hexagons, every number_of_tiles and
// pattern, default corners (through a 0-to-1 grey ramp) at random points,
// x and z in -20..20: per line x, z, then the values, sides 3, 4, 6 in turn.
#declare Counts = array[3][7] { {0, 1, 1, 1, 3, 4, 12}, {0, 1, 1, 2, 5, 12, 35}, {0, 1, 1, 3, 7, 22, 0} }
#declare Sides = array[3] {3, 4, 6}
#declare F = array[120]
#declare K = 0;
#for (S, 0, 2)
#for (T, 1, 6)
#for (P, 1, Counts[S][T])
#declare F[K] = function { pigment { pavement number_of_sides Sides[S] number_of_tiles T pattern P color_map { [0 rgb 0] [1 rgb 1] } } }
#declare K = K + 1;
#end
#end
#end
#declare R = seed(7);
#fopen O "pavement.txt" write
#for (I, 0, 99)
#declare Q = <rand(R)*40-20, 0, rand(R)*40-20>;
#write(O, str(Q.x,0,14), " ", str(Q.z,0,14))
#for (N, 0, K-1)
#write(O, " ", str(F[N](Q.x,Q.y,Q.z).red,0,14))
#end
#write(O, "\n")
#end
#fclose O
