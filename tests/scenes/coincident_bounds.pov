// Where POV-Ray's object order and bounds decide what a ray meets:
// - a transparent box standing on the floor plane: a ray inside the box
//   meets the box's bottom and the plane at the same distance, and the
//   plane (an unbounded object, tested first) is the hit;
// - a green box whose top is the same plane as a red floor seen from
//   above: the floor is the hit whichever comes first in the file.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 10 }
camera { location <0, 4, -7> look_at <0, 0.6, 0> angle 48 }
light_source { <-5, 9, -6> color rgb 1 }
box { <-4, -1, 1.5>, <-1.5, 0, 4> pigment { rgb <0, 0.8, 0> } }
plane { y, 0 pigment { checker color rgb <0.9, 0.3, 0.2> color rgb 0.95 } }
plane { z, 5 pigment { checker color rgb 0.2 color rgb 0.9 } }
box { <-0.8, 0, -0.8>, <0.8, 1.5, 0.8> rotate 25*y translate <-1.2, 0, -0.5>
  pigment { color rgbt <0.8, 1, 0.8, 0.9> }
  interior { ior 1.33 fade_distance 1 fade_power 2 fade_color <0.2, 0.6, 0.2> } }
