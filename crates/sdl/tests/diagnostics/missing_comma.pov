#version 3.7;
sphere { <0, 1, 0> 1 pigment { rgb 1 } }
box { <0, 0, 0>, <1, 1, 1> pigment { rgb <1, 0, 0> } scale }
