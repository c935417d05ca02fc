// An include file with an error on its third line.
#declare A = 1;
#declare B = A * ;
