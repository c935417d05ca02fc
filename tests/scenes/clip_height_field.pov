// An open cylinder clipped by a height field: the height field is solid
// below its surface at any depth, but POV-Ray bounds what it clips by the
// height field's box (its lowest to highest point), so rays that miss that
// box miss the cylinder, and rays that cross it meet the cylinder anywhere:
// a band of the front wall shows below the box's floor (rows 56 to 64),
// down to where the rays to it enter the box's front face.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 4, -7> look_at <0, 0.6, 0> angle 48 }
light_source { <-5, 9, -6> color rgb 1 }
plane { y, 0 pigment { checker color rgb <0.9, 0.3, 0.2> color rgb 0.95 } }
plane { z, 5 pigment { checker color rgb 0.2 color rgb 0.9 } }
object {
  cylinder { <0, -3, 0>, <0, 3, 0>, 0.7 open }
  clipped_by {
    height_field { function 32, 32 { 0.6 + 0.3*sin(x*9)*cos(y*7) }
      translate <-0.5, 0, -0.5> scale <2, 1.6, 2> translate <0, 0.4, 0> }
  }
  pigment { rgb <1, 0.8, 0.2> }
  translate <1.8, 0, 0>
}
