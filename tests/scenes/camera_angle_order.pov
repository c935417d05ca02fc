// A perspective camera's angle is applied after the whole block: `angle`
// written before `right` and `direction` still sets the field of view
// from the final right vector.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 3, -5> angle 55 direction z*3 right x*image_width/image_height look_at 0 }
light_source { <20, 40, -30> rgb 1 }
plane { y, -1 pigment { checker rgb 0.9, rgb 0.2 scale 0.3 } }
sphere { <1, 0, 2>, 1 pigment { rgb <1, 0.2, 0.1> } finish { phong 0.6 } }
sphere { <-1.5, -0.5, 0.5>, 0.5 pigment { rgb <0.2, 0.4, 1> } }
