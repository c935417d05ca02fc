#version 3.7;
global_settings { assumed_gamma 1 }
#declare F0 = function { pattern { granite } }
#declare F1 = function { pattern { marble } }
#declare F2 = function { pattern { marble turbulence 0.5 } }
#declare F3 = function { pattern { wood } }
#declare F4 = function { pattern { wood turbulence 0.3 } }
#declare F5 = function { pattern { agate } }
#declare F6 = function { pattern { spotted } }
#declare F7 = function { pattern { bumps } }
#declare F8 = function { pattern { dents } }
#declare F9 = function { pattern { wrinkles } }
#declare F10 = function { pattern { leopard } }
#declare F11 = function { pattern { ripples } }
#declare F12 = function { pattern { waves } }
#declare F13 = function { pattern { agate agate_turb 0.5 turbulence 0.3 octaves 3 } }
#declare F14 = function { pattern { marble turbulence <0.5,0.2,0.1> octaves 3 omega 0.6 lambda 2.5 } }
#declare F15 = function { pattern { onion } }
#declare F16 = function { pattern { spiral1 3 } }
#declare F17 = function { pattern { spiral2 3 } }
#declare F18 = function { pattern { radial } }
#declare F19 = function { pattern { cells } }
#declare F20 = function { pattern { crackle } }
#declare F21 = function { pattern { wrinkles turbulence 0.2 } }
#declare F22 = function { pattern { granite turbulence 0.2 } }
#declare F23 = function { pattern { bozo scale 0.5 } }
#declare F24 = function { pattern { spherical } }
#declare F25 = function { pattern { cylindrical } }
#declare F26 = function { pattern { boxed } }
#declare F27 = function { pattern { planar } }
#declare F28 = function { pattern { quilted } }
#declare F29 = function { pattern { leopard turbulence 0.3 } }
#declare F30 = function { pattern { wood turbulence 0.3 octaves 2 } }
#declare S=seed(11);
#fopen O "pats.txt" write
#for (I,0,99)
#declare P=<rand(S)*10-5, rand(S)*10-5, rand(S)*10-5>;
#write(O, str(P.x,0,14)," ",str(P.y,0,14)," ",str(P.z,0,14))
#write(O, " ",str(F0(P.x,P.y,P.z),0,14))
#write(O, " ",str(F1(P.x,P.y,P.z),0,14))
#write(O, " ",str(F2(P.x,P.y,P.z),0,14))
#write(O, " ",str(F3(P.x,P.y,P.z),0,14))
#write(O, " ",str(F4(P.x,P.y,P.z),0,14))
#write(O, " ",str(F5(P.x,P.y,P.z),0,14))
#write(O, " ",str(F6(P.x,P.y,P.z),0,14))
#write(O, " ",str(F7(P.x,P.y,P.z),0,14))
#write(O, " ",str(F8(P.x,P.y,P.z),0,14))
#write(O, " ",str(F9(P.x,P.y,P.z),0,14))
#write(O, " ",str(F10(P.x,P.y,P.z),0,14))
#write(O, " ",str(F11(P.x,P.y,P.z),0,14))
#write(O, " ",str(F12(P.x,P.y,P.z),0,14))
#write(O, " ",str(F13(P.x,P.y,P.z),0,14))
#write(O, " ",str(F14(P.x,P.y,P.z),0,14))
#write(O, " ",str(F15(P.x,P.y,P.z),0,14))
#write(O, " ",str(F16(P.x,P.y,P.z),0,14))
#write(O, " ",str(F17(P.x,P.y,P.z),0,14))
#write(O, " ",str(F18(P.x,P.y,P.z),0,14))
#write(O, " ",str(F19(P.x,P.y,P.z),0,14))
#write(O, " ",str(F20(P.x,P.y,P.z),0,14))
#write(O, " ",str(F21(P.x,P.y,P.z),0,14))
#write(O, " ",str(F22(P.x,P.y,P.z),0,14))
#write(O, " ",str(F23(P.x,P.y,P.z),0,14))
#write(O, " ",str(F24(P.x,P.y,P.z),0,14))
#write(O, " ",str(F25(P.x,P.y,P.z),0,14))
#write(O, " ",str(F26(P.x,P.y,P.z),0,14))
#write(O, " ",str(F27(P.x,P.y,P.z),0,14))
#write(O, " ",str(F28(P.x,P.y,P.z),0,14))
#write(O, " ",str(F29(P.x,P.y,P.z),0,14))
#write(O, " ",str(F30(P.x,P.y,P.z),0,14))
#write(O,"\n")
#end
#fclose O
