// mesh_camera, every distribution (Declare=MC=n). The meshes are built here
// (no include files): one small face per pixel, facing along its ray, listed
// clockwise as seen from the camera, as in POV-Ray's meshcam_macros.inc.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#ifndef (MC) #declare MC = 1; #end
#declare L = <1, 2.5, -6>;
#declare Dir0 = vnormalize(<0, 1, 0> - L);
#declare Rt0 = vnormalize(vcross(y, Dir0));
#declare Up0 = vcross(Dir0, Rt0);
// A face at O facing along D, of size S.
#macro Face(O, D, S)
  #local Rt = vnormalize(vcross(Up0, D));
  #local Up = vcross(D, Rt);
  triangle { O + S*2/3*Up, O + S*(Rt/2 - Up/3), O + S*(-Rt/2 - Up/3) }
#end
// Rows R0..R1-1 of a W x H grid; orthographic (view 8 units wide) or
// pinhole (54 degrees), with the camera at the origin.
#macro Grid(W, H, R0, R1, Ortho)
  mesh {
    #local J = R0;
    #while (J < R1)
      #local I = 0;
      #while (I < W)
        #local X = ((I + 0.5) / W - 0.5) * W / H;
        #local Y = 0.5 - (J + 0.5) / H;
        #if (Ortho)
          Face(6 * (X*Rt0 + Y*Up0), Dir0, 0.01)
        #else
          #local D = vnormalize(Dir0 + (X*Rt0 + Y*Up0) * 2 * tan(radians(27)));
          Face(D * 0.1, D, 0.001)
        #end
        #local I = I + 1;
      #end
      #local J = J + 1;
    #end
  }
#end
// A uv-mapped grid of N x M cells for distribution 3; Bend > 0 gives the
// vertex normals a fisheye spread (used with smooth).
#macro UvGrid(N, M, Bend)
  mesh2 {
    vertex_vectors { (N+1)*(M+1)
      #for (J, 0, M) #for (I, 0, N)
        8 * ((I/N) - 0.5) * Rt0 + 6 * (0.5 - J/M) * Up0,
      #end #end }
    normal_vectors { (N+1)*(M+1)
      #for (J, 0, M) #for (I, 0, N)
        vnormalize(Dir0 + Bend * (((I/N) - 0.5) * Rt0 + (0.5 - J/M) * Up0)),
      #end #end }
    uv_vectors { (N+1)*(M+1)
      #for (J, 0, M) #for (I, 0, N) <I/N, 1 - J/M>, #end #end }
    face_indices { N*M*2
      #for (J, 0, M-1) #for (I, 0, N-1)
        #local K = J*(N+1) + I;
        <K, K+1, K+N+2>, <K, K+N+2, K+N+1>,
      #end #end }
  }
#end
#declare W = image_width;
#declare H = image_height;
camera {
  #switch (MC)
  #case (1) // orthographic, distribution 0, origins pushed along the normals
    #declare M = Grid(W, H, 0, H, 1)
    mesh_camera { 1 0 mesh { M translate L } }
    location <0, 0, 0.5>
  #break
  #case (2) // pinhole, two rays a pixel from two meshes (distribution 0)
    #declare M = Grid(W, H, 0, H, 0)
    mesh_camera { 2 0 mesh { M translate L } mesh { M translate L + 0.02*Rt0 } }
  #break
  #case (3) // distribution 1: the faces of two meshes summed
    #declare M1 = Grid(W, H, 0, H/2, 0)
    #declare M2 = Grid(W, H, H/2, H, 0)
    mesh_camera { 1 1 mesh { M1 translate L } mesh { M2 translate L } }
  #break
  #case (4) // distribution 2: side-by-side sub-cameras
    #declare M = Grid(W/2, H, 0, H, 0)
    mesh_camera { 1 2 mesh { M translate L - 0.4*Rt0 } mesh { M translate L + 0.4*Rt0 } }
  #break
  #case (5) // distribution 3: uv lookup, flat faces, max distance 9
    #declare M = UvGrid(8, 6, 0)
    mesh_camera { 1 3 9 mesh { M translate L } }
  #break
  #case (6) // distribution 3 with smooth normals, shot backwards
    #declare M = UvGrid(8, 6, -1.2)
    mesh_camera { 1 3 mesh { M translate L + 8*Dir0 } smooth }
    direction <0, 0, -1>
  #break
  #end
}
light_source { <-5, 10, -8> color rgb 1 }
plane { y, 0 pigment { checker color rgb 1 color rgb 0.4 } }
sphere { <0, 1, 0>, 1 pigment { color rgb <1, 0.5, 0.3> } }
box { <2, 0, -1>, <3, 3, 1> pigment { color rgb <0.4, 0.6, 1> } }
cylinder { <-3, 0, 1>, <-3, 4, 1>, 0.5 pigment { color rgb <0.5, 1, 0.5> } }
sky_sphere { pigment { gradient y color_map { [0 color rgb <0.6, 0.7, 1>] [1 color rgb <0.1, 0.2, 0.6>] } } }
