// image_map pigments with the classic turbulence (after the transforms,
// whatever their order) and with turbulence and repeat warps.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { orthographic location <0, 0, -1> direction z right x*4 up y*3 }
#default { finish { ambient 1 diffuse 0 } }
#declare Img = pigment { image_map { png "tex_palette.png" interpolate 2 } translate -0.5 scale 1.4 }
box { <-2, 0, 0>, <0, 1.5, 1> pigment { Img turbulence 0.3*x octaves 2 rotate z*30 translate <-1, 0.75, 0> } }
box { <0, 0, 0>, <2, 1.5, 1> pigment { Img warp { turbulence <0.2, 0.3, 0> octaves 3 } rotate z*30 translate <1, 0.75, 0> } }
box { <-2, -1.5, 0>, <0, 0, 1> pigment { Img warp { repeat x*0.7 flip x } translate <-1, -0.75, 0> } }
box { <0, -1.5, 0>, <2, 0, 1> pigment { Img scale 0.5 warp { black_hole <0, 0, 0>, 0.5 } translate <1, -0.75, 0> } }
