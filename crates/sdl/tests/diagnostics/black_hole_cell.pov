// black_hole: POV-Ray widens a repeat cell too small for the hole (centre +
// radius) when it reads the repeat, and again for the turbulence; a centre
// below the radius is raised silently; turbulence without repeat does nothing
plane { z, 0 pigment { checker warp { black_hole <0.2, 1, 1>, 0.5 repeat <1, 1.2, 0> } } }
plane { z, 0 pigment { checker warp { black_hole <1, 1, 1>, 1 repeat <2, 3, 1.5> turbulence <0.5, 1.5, 1> } } }
plane { z, 0 pigment { checker warp { black_hole <1, 1, 1>, 1 turbulence 0.5 } } }
