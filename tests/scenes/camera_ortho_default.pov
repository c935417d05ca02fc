// An orthographic camera with neither right nor up written keeps the
// perspective camera's view at the look_at distance (here 8 x 6 units),
// also when it looks straight down along the sky vector.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { orthographic location 6*y look_at 0 }
light_source { <0, 300, 100>, color 1.5 }
plane { y, -3 pigment { checker color <0.1, 0.4, 0.9>, color <0.1, 0.6, 0.9> scale 0.5 } }
sphere { <-1.5, 0, 0>, 1 pigment { rgb <1, 0.8, 0.3> } finish { phong 0.5 } }
box { <0.5, -1, -1>, <2.5, 0.5, 1> pigment { rgb <0.8, 0.2, 0.2> } rotate y*20 }
