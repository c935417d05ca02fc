// tiling numbers: 25 to 27 warn (Penrose, not reproduced), 28 is an error as in POV-Ray
plane { y, 0 pigment { tiling 24 } }
plane { y, 0 pigment { tiling 26 } }
plane { y, 0 pigment { tiling 28 } }
