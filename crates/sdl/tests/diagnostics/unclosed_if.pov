#version 3.7;
#declare X = 1;
#if (X > 0)
  sphere { 0, 1 }
