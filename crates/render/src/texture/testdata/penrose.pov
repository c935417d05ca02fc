#version 3.7;
global_settings { assumed_gamma 1 }
// The Penrose tilings 25 to 27 (through a 0-to-1 grey ramp) at random
// points: 120 with x and z in -20..20, 40 in -1000..1000, 40 in -1e5..1e5.
#declare F = array[3]
#declare F[0] = function { pigment { tiling 25 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[1] = function { pigment { tiling 26 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare F[2] = function { pigment { tiling 27 color_map { [0 rgb 0] [1 rgb 1] } } }
#declare S=seed(25);
#fopen O "penrose.txt" write
#for (I,0,199)
#declare R = (I < 120 ? 20 : (I < 160 ? 1000 : 100000));
#declare P=<(rand(S)*2-1)*R, rand(S)*2-1, (rand(S)*2-1)*R>;
#write(O, str(P.x,0,14)," ",str(P.y,0,14)," ",str(P.z,0,14))
#for (N,0,2)
#write(O, " ",str(F[N](P.x,P.y,P.z).red,0,14))
#end
#write(O, "\n")
#end
#fclose O
