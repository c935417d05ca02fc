// The slope pattern on two spheres with ambient 1: left, a direction
// with its range and an altitude gradient (weighted by the vectors'
// lengths); right, point_at with a range. Pixels are pattern values.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0,0,-4> look_at 0 angle 40 }
#declare M = color_map { [0 rgb 0] [1 rgb 1] }
sphere { <-1.1,0,0>, 1 pigment { slope { -y*3, 0, 0.5 altitude y*2, -0.5, 0.8 } color_map { M } } finish { ambient 1 diffuse 0 } }
sphere { <1.1,0,0>, 1 pigment { slope { point_at <3,2,-3>, 0.2, 0.9 } color_map { M } } finish { ambient 1 diffuse 0 } }
