#version 3.7;
global_settings { assumed_gamma 1 }
#declare F0 = function { pattern { gradient x sine_wave } }
#declare F1 = function { pattern { gradient x scallop_wave } }
#declare F2 = function { pattern { gradient x cubic_wave } }
#declare F3 = function { pattern { gradient x poly_wave 2 } }
#declare F4 = function { pattern { gradient x triangle_wave } }
#declare F5 = function { pattern { gradient x sine_wave frequency 2 phase 0.3 } }
#declare F6 = function { pattern { quilted } }
#declare F7 = function { pattern { quilted control0 0.2 control1 0.9 } }
#declare F8 = function { pattern { cells } }
#declare F9 = function { pattern { crackle } }
#declare F10 = function { pattern { crackle form <1,0,0> } }
#declare F11 = function { pattern { crackle metric 1 } }
#declare F12 = function { pattern { crackle solid } }
#declare F13 = function { pattern { crackle offset 0.5 } }
#declare F14 = function { pattern { hexagon } }
#declare F15 = function { pattern { brick } }
#declare F16 = function { pattern { bozo } }
#declare F17 = function { pattern { bozo } }
#declare F18 = function { pattern { checker } }
#declare F19 = function { pattern { boxed } }
#declare F20 = function { pattern { cylindrical } }
#declare F21 = function { pattern { planar } }
#declare F22 = function { pattern { spherical } }
#declare F23 = function { pattern { onion } }
#declare F24 = function { pattern { leopard } }
#declare F25 = function { pattern { bozo } }
#declare F26 = function { pattern { bozo } }
#declare F27 = function { pattern { bozo } }
#declare F28 = function { pattern { cubic } }
#declare F29 = function { pattern { mandel 50 } }
#declare F30 = function { pattern { julia <0.3,0.5> 50 } }
#declare F31 = function { pattern { magnet 1 mandel 30 } }
#declare F32 = function { pattern { bozo } }
#declare F33 = function { pattern { gradient <1,2,0> } }
#declare F34 = function { pattern { granite noise_generator 1 } }
#declare F35 = function { pattern { bozo noise_generator 3 } }
#declare S=seed(5);
#fopen O "pats2.txt" write
#for (I,0,99)
#declare P=<rand(S)*3-1.5, rand(S)*3-1.5, rand(S)*3-1.5>;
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
#write(O, " ",str(F31(P.x,P.y,P.z),0,14))
#write(O, " ",str(F32(P.x,P.y,P.z),0,14))
#write(O, " ",str(F33(P.x,P.y,P.z),0,14))
#write(O, " ",str(F34(P.x,P.y,P.z),0,14))
#write(O, " ",str(F35(P.x,P.y,P.z),0,14))
#write(O,"\n")
#end
#fclose O
