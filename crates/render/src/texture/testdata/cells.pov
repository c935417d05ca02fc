#version 3.7;
global_settings{assumed_gamma 1}
#declare F = function { pattern { cells } }
#fopen O "cells.txt" write
#for (X,-3,3) #for (Y,-3,3) #for (Z,-3,3)
  #write(O, X," ",Y," ",Z," ",str(F(X+0.5,Y+0.5,Z+0.5),0,17),"\n")
#end #end #end
#fclose O
camera{} sphere{0,1 pigment{rgb 1}}
