#declare Offset = <1, 2, 3> + Missing;
