// A small radiosity room: one light, coloured walls bleeding onto white
// ones, recursion_limit 1 and the defaults otherwise.
#version 3.7;
global_settings { assumed_gamma 1 radiosity { count 60 error_bound 0.6 recursion_limit 1 } }
#default { finish { ambient 0 diffuse 0.8 } }
camera { location <0, 1.5, -3.5> look_at <0, 1.2, 0> angle 60 }
light_source { <0, 2.7, -0.5> rgb 1.2 }
box { <-2, 0, -4>, <2, 3, 2> pigment { rgb 1 } hollow }
box { <-2, 0, -4>, <-1.95, 3, 2> pigment { rgb <1, 0.2, 0.2> } }
box { <1.95, 0, -4>, <2, 3, 2> pigment { rgb <0.2, 1, 0.2> } }
sphere { <0.4, 0.5, 0.3>, 0.5 pigment { rgb 1 } }
box { <-1, 0, -0.2>, <-0.3, 1.1, 0.6> rotate y*20 pigment { rgb <0.9, 0.9, 0.3> } }
