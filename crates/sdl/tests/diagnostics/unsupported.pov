#version 3.7;
global_settings { assumed_gamma 1.0 radiosity { count 100, 1000 } }
sphere { 0, 1 photons { target reflection on } }
sphere { 0, 1 interior { media { emission 1 } } radiosity { importance 0.5 } }
sphere { 0, 1 pigment { rgb 1 } finish { phong 1 } }
#error "stop here to show the warnings"
