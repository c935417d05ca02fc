#version 3.7;
#macro Inner(X) #local Y = X * ; #end
#macro Outer(X) Inner(X + 1) #end
Outer(1)
