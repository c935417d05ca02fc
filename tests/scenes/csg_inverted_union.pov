// An inverted union loses the surfaces inside its other members, as a
// merge: the walls between overlapping holes of a difference, an inverse
// union clipped open, and a union inverted twice (the inverse of a
// difference that subtracts it).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2.2, -6> look_at <0, 0, 0.3> angle 52 }
light_source { <-3, 6, -7> rgb 1 }
light_source { <4, 2, -5> rgb 0.4 }
#declare Holes = union {
  sphere { <-0.35, 0, 0>, 0.6 pigment { rgb <1, 0.3, 0.3> } }
  sphere { < 0.35, 0, 0>, 0.6 pigment { rgb <0.3, 1, 0.3> } }
  cylinder { <0, -0.8, 0>, <0, 0.8, 0>, 0.25 pigment { rgb <0.3, 0.4, 1> } }
}
#declare Open = box { <-1.1, -1, 0>, <1.1, 1, 1> }
difference { object { Open } object { Holes } pigment { rgb 0.8 } translate <-1.25, 0.9, 0> }
object { Holes inverse clipped_by { object { Open } } translate <1.25, 0.9, 0> }
#declare D = difference { box { -1.5, 1.5 } object { Holes } }
object { D inverse clipped_by { object { Open } } translate <0, -1.3, 0> }
plane { y, -2.6 pigment { checker rgb 0.9 rgb 0.6 } }
