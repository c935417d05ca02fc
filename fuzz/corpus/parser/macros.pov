#version 3.7;
#include "colors.inc"
#macro Ball(P, optional R)
  #ifndef (local.R) #local R = 1; #end
  sphere { P, R pigment { color Red } }
#end
#macro Fact(N) #if (N <= 1) 1 #else N * Fact(N - 1) #end #end
#macro SetIt(V) #declare V = 5; #end
#declare Q = 0; SetIt(Q)
#declare F5 = Fact(5);
union { Ball(<0, 1, 0>) Ball(<1, 0, 0>, 0.5) translate y * F5 / 120 }
camera { location <0, 2, -5> look_at 0 angle 40 }
light_source { <10, 10, -10> rgb 1 }
plane { y, 0 pigment { checker White Black } finish { phong 1 reflection { 0.2 } } }
box { -1, 1 texture { pigment { gradient x color_map { [0 rgb 0] [1 rgbft <1,1,1,0.5,0.1>] } } } rotate <0, 45, 0> }
#fopen Out "fuzz_out.txt" write #write(Out, "x", str(F5, 0, 0), "\n") #fclose Out
