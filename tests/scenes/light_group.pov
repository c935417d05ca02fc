// light_group: group lights light only their group's objects, global_lights
// (off by default), nested groups inheriting their parents' lights, and
// light groups inside CSG (the manual's examples).
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 3, -10> look_at <0, 0.5, 0> angle 50 }
light_source { <0, 20, -20> rgb 0.6 }
plane { y, -1 pigment { rgb 0.8 } }
#declare RedLight = light_source { <-50, 50, -50> rgb <1, 0, 0> };
light_group {
  light_source { RedLight }
  sphere { <-3, 0, 0>, 1 pigment { rgb 1 } }
  global_lights off
}
#declare L1 = light_group {
  light_source { <10, 10, 0>, rgb <1, 0, 0> }
  light_source { <0, 0, -100>, rgb <0, 0, 1> }
  sphere { 0, 1 pigment { rgb 1 } }
}
light_group {
  light_source { <0, 100, 0>, rgb 0.5 }
  light_group { L1 translate <0, 0, 0> }
  global_lights on
}
difference {
  light_group {
    sphere { 0, 1 pigment { rgb 1 } }
    light_source { <-100, 0, -100> rgb <1, 0, 0> }
    global_lights off
  }
  light_group {
    sphere { <0, 1, 0>, 1 pigment { rgb 1 } }
    light_source { <100, 100, 0> rgb <0, 0, 1> }
    global_lights off
  }
  rotate <-45, 0, 0>
  translate <3, 0.5, 0>
}
