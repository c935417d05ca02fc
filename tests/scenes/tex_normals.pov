// Normal perturbations on a 4x3 grid of tiles lit by three coloured
// parallel lights from the viewer's side, so each channel reads one
// component of the shading normal: checks the dedicated bump functions,
// sampled pattern normals, bump_size, scaling and normal_map / average.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -10> look_at 0 right x*4 up y*3 }
light_source { <0, 0, -1000> rgb <0.5, 0, 0> parallel point_at 0 }
light_source { <1000, 0, -1000> rgb <0, 0.7, 0> parallel point_at 0 }
light_source { <0, 1000, -1000> rgb <0, 0, 0.7> parallel point_at 0 }
#default { finish { ambient 0 diffuse 1 } }
#macro Tile(Col, Row, Nrm)
  box { <-2 + Col, 0.5 - Row, 0>, <-1 + Col, 1.5 - Row, 1> pigment { rgb 1 } normal { Nrm } }
#end
Tile(0, 0, normal { bumps 0.8 scale 0.2 })
Tile(1, 0, normal { dents 2 scale 0.3 })
Tile(2, 0, normal { wrinkles 0.6 scale 0.4 })
Tile(3, 0, normal { ripples 0.5 frequency 4 scale 0.5 })
Tile(0, 1, normal { gradient x 2 scale 0.2 })
Tile(1, 1, normal { onion 1.5 scale 0.3 translate <-1, 0, 0> })
Tile(2, 1, normal { granite 0.4 scale 0.5 })
Tile(3, 1, normal { bozo 1 slope_map { [0 <0, 1>] [0.5 <1, 0>] [1 <0, -1>] } scale 0.2 })
Tile(0, 2, normal { average normal_map { [1 gradient x 2 scale 0.2] [1 gradient y 2 scale 0.2] } })
Tile(1, 2, normal { gradient y normal_map { [0 bumps 1 scale 0.1] [1 ripples 1 scale 0.3] } })
Tile(2, 2, normal { bumps 0.4 scale <0.1, 0.3, 0.2> rotate z*30 })
Tile(3, 2, normal { hexagon 0.5 scale 0.15 })
