// Rainbows: colour map with filter and transmit, arc_angle and falloff_angle,
// a finite distance showing on the ground (atmosphere.rs apply_rainbows).
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 2, -10> look_at <0, 4, 0> angle 90 }
light_source { <-20, 40, -30> rgb 1 }
background { rgb <0.3, 0.5, 0.9> }
plane { y, 0 pigment { checker rgb <0.6, 0.6, 0.5> rgb <0.2, 0.4, 0.2> scale 2 } }
rainbow {
  direction <-0.2, -0.3, 1> angle 40 width 12 distance 40
  arc_angle 140 falloff_angle 60 up <0.3, 1, 0>
  color_map { [0 rgbf <1, 0, 1, 1>] [0.2 rgbf <0.3, 0.3, 1, 0.6>] [0.5 rgbft <0.2, 1, 0.2, 0.5, 0.2>]
              [0.8 rgbf <1, 0.5, 0.1, 0.6>] [1 rgbf <1, 0.1, 0.1, 1>] }
}
rainbow {
  direction <-0.2, -0.3, 1> angle 25 width 6 distance 1e7
  color_map { [0 rgbt <1, 1, 1, 0.9>] [0.5 rgbt <1, 0.9, 0.6, 0.4>] [1 rgbt <1, 1, 1, 0.9>] }
}
