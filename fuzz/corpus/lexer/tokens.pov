/* nested /* comment */ */ // line
#declare a_1 = .5e-3 + 1e3 + 0.5 + 7.;
#declare S = "esc \" \\ \n \t \u0041";
<1,2,3> != >= <= & | ? : ! . [ ] { } ( ) ;
# end
#
