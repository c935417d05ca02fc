#version 3.7;
global_settings { noise_generator NG assumed_gamma 1 }
#declare F1 = function { pattern { bozo } }
#declare F2 = function { pattern { bozo turbulence 0.5 } }
#declare F3 = function { pattern { bozo turbulence 0.7 octaves 3 omega 0.6 lambda 2.5 } }
#declare GX = function { pattern { gradient x warp { turbulence 0.1 octaves 1 } } }
#declare GY = function { pattern { gradient y warp { turbulence 0.1 octaves 1 } } }
#declare GZ = function { pattern { gradient z warp { turbulence 0.1 octaves 1 } } }
#declare S=seed(7);
#fopen O concat("pts",str(NG,0,0),".txt") write
#for (I,0,199)
#declare P=<rand(S)*20-10, rand(S)*20-10, rand(S)*20-10>;
#write(O, str(P.x,0,12)," ",str(P.y,0,12)," ",str(P.z,0,12)," ",str(F1(P.x,P.y,P.z),0,12)," ",str(F2(P.x,P.y,P.z),0,12)," ",str(F3(P.x,P.y,P.z),0,12)," ")
#declare Q=<floor(P.x)+0.5, floor(P.y)+0.5, floor(P.z)+0.5>;
#write(O, str(Q.x,0,12)," ",str(Q.y,0,12)," ",str(Q.z,0,12)," ",str(GX(Q.x,P.y,P.z),0,12)," ",str(GY(P.x,Q.y,P.z),0,12)," ",str(GZ(P.x,P.y,Q.z),0,12),"\n")
#end
#fclose O
