// Interior fade: fade_distance, fade_power 0 to 3 and 1000 (exponential),
// fade_color; light fading along camera rays and along shadow rays.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 6, -12> look_at <0, 0, 0> angle 50 }
light_source { <6, 12, -4> rgb 1.2 }
plane { y, -1 pigment { checker rgb <0.9, 0.8, 0.2>, rgb <0.2, 0.6, 0.2> scale 0.8 } }
#declare P = array[5] { 0, 1, 2, 3, 1000 }
#for (I, 0, 4)
sphere { <-4.4 + I*2.2, 0.2, 0>, 1
  pigment { rgbt <1, 1, 1, 0.9> } finish { ambient 0 diffuse 0 phong 1 phong_size 200 }
  interior { ior 1.05 fade_distance 1.2 fade_power P[I] fade_color rgb <0.8, 0.2, 0.1> * (I/4) }
}
#end
