// pavement: single tiles with default corners are reproduced; the rest warns
plane { y, 0 pigment { pavement number_of_sides 6 interior 2 } }
plane { y, 0 pigment { pavement number_of_tiles 3 exterior 1 form 2 } }
plane { y, 0 pigment { pavement number_of_sides 5 } }
