#version 3.7;
#macro Two(A, B) A + B #end
#declare Z = Two(1, 2, 3);
