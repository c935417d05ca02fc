#version 3.7;
#include "/etc/hostname"
