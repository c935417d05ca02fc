#version 3.7;
#macro Ball(P)
  sphere { P, 1 pigment { color Nope } }
#end
Ball(<0, 1, 0>)
