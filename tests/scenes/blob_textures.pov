// Textures of single blob components: blended by each component's share of
// the field; a component without a texture takes the blob's; a negative
// component's texture shows where it cuts in; component transforms move
// their textures.
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { location <0, 1.5, -5> look_at <0, 0.2, 0> angle 50 }
light_source { <-5, 10, -10> rgb 1 }
plane { y, -1 pigment { checker rgb 0.9 rgb 0.5 } }
blob { threshold 0.5
  sphere { <-0.8, 0, 0>, 1, 1 pigment { rgb <1, 0.2, 0.1> } finish { phong 0.8 } }
  sphere { <0.8, 0, 0>, 1, 1 }
  cylinder { <0, -0.6, -0.9>, <0, 0.6, -0.9>, 0.5, -0.6 pigment { rgb <0.1, 0.9, 0.2> } }
  sphere { 0, 1, 1 pigment { checker rgb 1 rgb <0.8, 0.6, 0> scale 0.1 } scale <0.4, 1.2, 0.4> translate <0, 0.7, 0.3> }
  pigment { rgb <0.2, 0.3, 1> }
  finish { specular 0.5 }
  rotate 20*y
}
