#version 3.7;
// Waves at 4000 random points; testdata/waves.txt keeps every 200th line.
global_settings { assumed_gamma 1 }
#declare F = function { pattern { waves } }
#declare R = seed(7);
#fopen O "waves.txt" write
#for (I,0,3999)
  #declare P = <rand(R),rand(R),rand(R)>*6-3;
  #write(O, str(P.x,0,10)," ",str(P.y,0,10)," ",str(P.z,0,10)," ",str(F(P.x,P.y,P.z),0,14),"\n")
#end
#fclose O
camera{} sphere{0,1 pigment{rgb 1}}
