#version 3.7;
#declare A = array[3] {1, 2, 3}
#declare M = array[2][2] {{1, 2}, {3, 4}}
#local I = 0;
#while (I < dimension_size(A, 1))
  #switch (A[I])
    #case (1) #debug "one\n" #break
    #range (2, 3) #debug concat("r", str(A[I], 0, 0), "\n") #break
    #else #warning "other"
  #end
  #local I = I + 1;
#end
#for (J, 0, 3, 1.5) #declare K = J * 2; #end
#ifdef (K) #undef K #end
#ifndef (K) #declare S = substr("hello", 2, 3); #end
#if (strcmp(S, "ell") = 0 & (1 ? 1 : 0)) #declare T = <1, 2, 3> * 2 + <1, 2>; #elseif (0) #else #end
#declare R = seed(42); #declare X = rand(R);
#declare F = function(x, y, z) { sqrt(x*x + y*y) - 1 + select(z, 0, 1) }
#declare V = F(1, 2, 3);
#declare Sp = spline { cubic_spline -1, <0,0,0>, 0, <1,1,0>, 1, <2,0,0>, 2, <3,1,0> }
#declare P = Sp(0.5);
