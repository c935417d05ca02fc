// tiling numbers: 25 warns (Penrose, not reproduced), 28 is an error as in POV-Ray
plane { y, 0 pigment { tiling 24 } }
plane { y, 0 pigment { tiling 25 } }
plane { y, 0 pigment { tiling 28 } }
