// Measures the quilted normal on the plane AX·p = Y (quilted_normal_edge.txt:
// AXI=1, Y=-1, 32x32, +FP16 File_Gamma=1.0 -A): each light's channel reads
// the normal's component along it (red <1,1,0>/√2, green y, blue <0,1,-1>/√2).
#version 3.7;
global_settings { assumed_gamma 1 ambient_light 0 }
#ifndef (Y) #declare Y=0; #end
#ifndef (AXI) #declare AXI=0; #end
#declare AXS = array[3]{x,y,z}
#declare AX = AXS[AXI];
#declare U = <AX.y+AX.z, AX.x, 0>;
#declare V = vcross(AX, U);
camera { orthographic location AX*(Y+5) look_at AX*Y right U*4 up V*4 sky V }
light_source { (AX+U)*100 rgb <1,0,0> parallel point_at 0 }
light_source { AX*100 rgb <0,1,0> parallel point_at 0 }
light_source { (AX+V)*100 rgb <0,0,1> parallel point_at 0 }
plane { AX, Y pigment { rgb 1 } finish { ambient 0 diffuse 1 } normal { quilted 0.6 control0 0.3 control1 0.8 translate <0.1,0.2,0.3>*(1-AX) } }
