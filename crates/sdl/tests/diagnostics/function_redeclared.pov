#version 3.7;
// POV-Ray 3.7 refuses to overwrite a function, even from a macro's local
// scope: "Redeclaring functions is not allowed - #undef the function first!"
#declare F = function(x) { x * 2 }
#undef F
#declare F = function(x) { x * 3 }
#macro Twice() #local G = function(x) { x * 4 } #end
Twice() Twice()
#macro Shadow() #local F = function(x) { x * 5 } #end
Shadow()
