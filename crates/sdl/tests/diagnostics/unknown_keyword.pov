#version 3.7;
spher { 0, 1 pigment { rgb 1 } }
