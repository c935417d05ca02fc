#version 3.7;
#declare Missing_Not = 1;
#include "undefined_in.inc"
