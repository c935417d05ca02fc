#version 3.7;
global_settings { assumed_gamma 1 }
// tiling 1 to 24 (through a 0-to-1 grey ramp) at random points, x and z in -20..20.
#declare F = array[25]
#declare F[1] = function { pigment { tiling 1 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[2] = function { pigment { tiling 2 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[3] = function { pigment { tiling 3 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[4] = function { pigment { tiling 4 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[5] = function { pigment { tiling 5 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[6] = function { pigment { tiling 6 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[7] = function { pigment { tiling 7 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[8] = function { pigment { tiling 8 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[9] = function { pigment { tiling 9 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[10] = function { pigment { tiling 10 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[11] = function { pigment { tiling 11 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[12] = function { pigment { tiling 12 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[13] = function { pigment { tiling 13 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[14] = function { pigment { tiling 14 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[15] = function { pigment { tiling 15 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[16] = function { pigment { tiling 16 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[17] = function { pigment { tiling 17 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[18] = function { pigment { tiling 18 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[19] = function { pigment { tiling 19 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[20] = function { pigment { tiling 20 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[21] = function { pigment { tiling 21 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[22] = function { pigment { tiling 22 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[23] = function { pigment { tiling 23 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[24] = function { pigment { tiling 24 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare S=seed(11);
#fopen O "tilings.txt" write
#for (I,0,199)
#declare P=<rand(S)*40-20, rand(S)*2-1, rand(S)*40-20>;
#write(O, str(P.x,0,14)," ",str(P.y,0,14)," ",str(P.z,0,14))
#for (N,1,24)
#write(O, " ",str(F[N](P.x,P.y,P.z).red,0,14))
#end
#write(O, "\n")
#end
#fclose O
