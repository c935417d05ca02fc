// Dispersion: a glass prism and sphere splitting white stripes into
// spectra (dispersion, dispersion_samples), with fade in the sphere.
#version 3.7;
global_settings { assumed_gamma 1 max_trace_level 8 }
camera { location <0, 1, -8> look_at <0, 0.6, 0> angle 45 }
light_source { <-5, 10, -10> rgb 1 }
plane { z, 6 pigment { gradient x color_map { [0.0 rgb 0.02] [0.9 rgb 0.02] [0.9 rgb 1.5] [1 rgb 1.5] } scale 0.7 } finish { ambient 1 diffuse 0 } }
plane { y, -1 pigment { checker rgb 0.1, rgb 0.5 } }
intersection {
  plane { -z, 0.3 }
  plane { z, 0 rotate -30*y translate z*0.3 }
  box { <-1.6, -0.9, -1>, <-0.2, 2.2, 2> }
  pigment { rgbf 1 } finish { ambient 0 diffuse 0 reflection 0.05 }
  interior { ior 1.5 dispersion 1.15 dispersion_samples 9 }
}
sphere { <1.2, 0.4, 0>, 1
  pigment { rgbf <0.95, 1, 0.95, 0.95> } finish { ambient 0 diffuse 0 phong 0.5 }
  interior { ior 1.45 dispersion 1.08 fade_distance 2 fade_power 2 fade_color rgb <0.6, 0.8, 1> }
}
