// no_radiosity: the left emitting sphere lights the wall through radiosity,
// the right one is invisible to radiosity's rays (but seen by the camera
// and in the mirror: no_image and no_reflection do not hide objects from
// radiosity, no_radiosity hides them from radiosity only).
#version 3.7;
global_settings { assumed_gamma 1.0
  radiosity { count 200 error_bound 0.4 recursion_limit 1 nearest_count 10 pretrace_end 0.02 } }
camera { location <0, 1.2, -4> look_at <0, 1, 0> angle 55 }
plane { z, 1 pigment { rgb 1 } finish { ambient 0 diffuse 1 } }
plane { y, 0 pigment { rgb <0.8, 0.8, 0.7> } finish { ambient 0 diffuse 1 } }
sphere { <-1, 1, 0>, 0.45 pigment { rgb <1, 0.3, 0.1> } finish { ambient 0 diffuse 0 emission 3 } }
sphere { <1, 1, 0>, 0.45 pigment { rgb <0.1, 0.4, 1> } finish { ambient 0 diffuse 0 emission 3 } no_radiosity }
sphere { <0, 0.4, -0.5>, 0.4 pigment { rgb <0.2, 1, 0.2> } finish { ambient 0 diffuse 0 emission 2 } no_reflection }
