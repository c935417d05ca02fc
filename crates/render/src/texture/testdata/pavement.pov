#version 3.7;
global_settings { assumed_gamma 1 }
// pavement with squares, number_of_tiles 1 to 6, every pattern, default
// corners (through a 0-to-1 grey ramp) at random points, x and z in -20..20.
#declare Counts = array[7] {0, 1, 1, 2, 5, 12, 35}
#declare F = array[60]
#declare K = 0;
#for (T, 1, 6)
#for (P, 1, Counts[T])
#declare F[K] = function { pigment { pavement number_of_sides 4 number_of_tiles T pattern P color_map { [0 rgb 0] [1 rgb 1] } } }
#declare K = K + 1;
#end
#end
#declare S = seed(7);
#fopen O "pavement.txt" write
#for (I, 0, 99)
#declare Q = <rand(S)*40-20, 0, rand(S)*40-20>;
#write(O, str(Q.x,0,14), " ", str(Q.z,0,14))
#for (N, 0, K-1)
#write(O, " ", str(F[N](Q.x,Q.y,Q.z).red,0,14))
#end
#write(O, "\n")
#end
#fclose O
