// bump_map as POV-Ray draws it: heights from file values (RGB, palette
// index, 8-bit grey rounded to whole levels), the three-sample relief,
// interpolate 0/2/4, once, map types 0/1/2, a negative bump_size, a
// bump_size after the map, and a pattern transform that is not uniform.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 1.5, -9> look_at <0, 0.6, 0> angle 48 }
light_source { <-6, 9, -10> rgb 1 }
light_source { <8, 3, -6> rgb 0.4 }

#declare F = finish { ambient 0.1 diffuse 0.8 phong 0.6 phong_size 30 }

// RGB PNG, bilinear, on a face turned away from the camera.
box { <-1.3, -1, -0.05>, <1.3, 1, 0.05>
  pigment { rgb <1, 0.9, 0.7> } finish { F }
  normal { bump_map { png "tex_img.png" interpolate 2 bump_size 3 }
           translate <-0.45, -0.45, 0> scale <2.4, 1.9, 1> }
  rotate y*25 translate <-2.6, 1.4, 0.5>
}

// Palette GIF heights by index, wrapped around a sphere.
sphere { 0, 1
  pigment { rgb 0.9 } finish { F }
  normal { bump_map { gif "tex_img.gif" map_type 1 use_index bump_size 0.15 } }
  rotate y*-30 translate <0, 1.3, 0>
}

// 8-bit greyscale PNG, once, normalized distance, negative bump_size,
// a turned and stretched pattern.
sphere { 0, 1
  pigment { rgb <0.7, 0.9, 1> } finish { F }
  normal { bump_map { png "tex_bump_grey.png" once interpolate 4 bump_size -8 }
           translate -0.5 rotate z*20 scale <1.8, 1.2, 1> }
  translate <2.5, 1.3, 0>
}

// PGM on a cylinder; the bump_size after the map overrides its own.
cylinder { <0, -1, 0>, <0, 0.2, 0>, 0.7
  pigment { rgb <1, 0.8, 0.8> } finish { F }
  normal { bump_map { pgm "tex_img.pgm" map_type 2 bump_size 1 } bump_size 5
           scale <1, 1.2, 1> translate -y }
  rotate y*40 translate <-0.9, -0.3, -2>
}

// RGB PPM under the objects, repeated, nearest texels.
plane { y, -1.3
  pigment { rgb 0.8 } finish { F }
  normal { bump_map { ppm "tex_img.ppm" bump_size 2 } rotate x*90 scale 1.5 }
}
