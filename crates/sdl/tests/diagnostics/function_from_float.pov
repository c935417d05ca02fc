#version 3.7;
// Other changes of kind are allowed; a float cannot become a function.
#declare Size = <1, 2, 3>;
#declare Size = sphere { 0, 1 }
#declare Size = 2;
#declare A = array[2]
#declare A[0] = function(x) { x }
#declare A[1] = function(x) { x * 2 }
#declare Size = function(x) { x }
