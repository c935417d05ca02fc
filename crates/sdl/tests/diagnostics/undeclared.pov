#version 3.7;
#declare R = 2;
sphere { 0, R + Radius }
