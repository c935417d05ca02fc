// pavement: every layout and every exterior, interior and form is
// reproduced, with no warning; POV-Ray's range errors are errors
plane { y, 0 pigment { pavement number_of_sides 6 interior 2 } }
plane { y, 0 pigment { pavement number_of_tiles 3 exterior 1 form 2 number_of_sides 4 } }
plane { y, 0 pigment { pavement number_of_sides 4 number_of_tiles 5 pattern 12 } }
plane { y, 0 pigment { pavement number_of_sides 5 } }
