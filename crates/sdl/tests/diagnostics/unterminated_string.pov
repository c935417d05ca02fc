#version 3.7;
#declare Name = "never closed;
sphere { 0, 1 }
