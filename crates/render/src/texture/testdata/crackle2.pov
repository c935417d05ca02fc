#version 3.7;
global_settings{assumed_gamma 1}
#declare F0 = function { pattern { crackle metric 3 form <1,0,0> } }
#declare F1 = function { pattern { crackle metric 2 offset 0.5 form <1,0,0> } }
#declare F2 = function { pattern { crackle metric 2.5 form <1,0,0>} }
#declare F3 = function { pattern { crackle metric 3 form <0,0.5,0>} }
#declare F4 = function { pattern { crackle metric 1 offset 0.3 form <1,0,0>} }
#declare F5 = function { pattern { crackle metric 3 form <0,0,0.3>} }
#declare R = seed(7);
#fopen O "crackle2.txt" write
#for (I,0,399)
  #declare P = <rand(R),rand(R),rand(R)>*20-10;
  #write(O, vstr(3,P," ",0,17)," ",str(F0(P.x,P.y,P.z),0,17)," ",str(F1(P.x,P.y,P.z),0,17)," ",str(F2(P.x,P.y,P.z),0,17)," ",str(F3(P.x,P.y,P.z),0,17)," ",str(F4(P.x,P.y,P.z),0,17)," ",str(F5(P.x,P.y,P.z),0,17),"\n")
#end
#fclose O
camera{} sphere{0,1 pigment{rgb 1}}
