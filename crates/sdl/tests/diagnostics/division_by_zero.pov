#version 3.7;
#declare Zero = 0;
#declare A = 1 / Zero;
#debug concat(str(A, 0, 3), "\n")
#error "stop"
