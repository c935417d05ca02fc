#version 3.7;
#declare A = array[2]
#declare A[0] = function(x) { x }
#declare A[0] = 3;
