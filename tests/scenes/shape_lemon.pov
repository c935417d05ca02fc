// lemon (POV-Ray 3.8's shape; POV-Ray 3.7 has none): strahl draws the
// lemon; the reference, rendered by POV-Ray 3.7, draws the same surface of
// revolution as a fine lathe (an arc of radius inner_radius through the rims
// of the two end discs, bulging outwards), closed by its end discs.
#version 3.7;
global_settings { assumed_gamma 1 }
camera { location <0, 2.5, -7> look_at <0, 0.6, 0> angle 45 }
light_source { <-5, 8, -6> rgb 1 }
light_source { <6, 3, -4> rgb 0.4 }
plane { y, -1 pigment { checker rgb 0.3, rgb 0.7 } }
#macro Arc(R0, R1, H, R, N)
  #local P1 = <R0, 0>; #local P2 = <R1, H>;
  #local Ch = P2 - P1; #local Q = vlength(Ch); #local U = Ch / Q;
  #local T = <-U.y, U.x>;
  #local C = (P1 + P2) / 2 + T * sqrt(R*R - Q*Q/4);
  #local A1 = atan2(P1.y - C.y, P1.x - C.x);
  #local A2 = atan2(P2.y - C.y, P2.x - C.x);
  lathe { linear_spline N + 1 + (R0 > 0) + (R1 > 0)
    #if (R0 > 0) <0, 0>, #end
    #for (I, 0, N)
      #local A = A1 + (A2 - A1) * I / N;
      #if (I > 0) , #end <max(0, C.x + R * cos(A)), C.y + R * sin(A)>
    #end
    #if (R1 > 0) , <0, H> #end
  }
#end
#macro Lemon(R0, R1, H, R)
  #ifdef (STRAHL)
    lemon { <0, 0, 0>, R0, <0, H, 0>, R1, R }
  #else
    Arc(R0, R1, H, R, 400)
  #end
#end
object { Lemon(0.3, 0.2, 2.2, 1.5) pigment { rgb <1, 0.85, 0.1> } finish { phong 0.5 } translate <-2, -1, 0> }
object { Lemon(0.0, 0.0, 2.0, 1.2) pigment { rgb <0.3, 0.8, 0.3> } finish { phong 0.5 } rotate z*-20 translate <0, -0.6, 0> }
object { Lemon(0.6, 0.1, 1.6, 3.0) pigment { rgb <0.8, 0.3, 0.2> } finish { phong 0.5 } translate <2, -1, 0> }
