#version 3.7;
#include "bad_include.inc"
