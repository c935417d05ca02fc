// Fade applies where a ray leaves the faded object again: not to a ray
// that meets another object inside it (the sphere in the left box), nor
// to one that leaves through a part clipped away (the right box, its back
// cut off), as POV-Ray 3.7 does.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2, -6> look_at <0, 0.6, 0> angle 50 }
light_source { <-3, 8, -6> color rgb 1 }
plane { y, 0 pigment { checker rgb 0.8 rgb 0.4 } }
plane { z, 3 pigment { rgb <0.4, 0.6, 0.9> } }
#declare Glass = interior { ior 1.2 fade_distance 0.3 fade_power 2 fade_color <0.9, 0.5, 0.2> }
box { <-2.4, 0.05, -0.6>, <-0.4, 1.6, 0.6>
  pigment { rgbf <1, 1, 1, 0.95> } finish { ambient 0 diffuse 0 phong 0.5 }
  interior { Glass }
}
sphere { <-1.4, 0.8, 0>, 0.35 pigment { rgb <1, 0.2, 0.2> } }
box { <0.4, 0.05, -0.6>, <2.4, 1.6, 0.6>
  pigment { rgbf <1, 1, 1, 0.95> } finish { ambient 0 diffuse 0 phong 0.5 }
  interior { Glass }
  clipped_by { plane { z, 0 } }
}
