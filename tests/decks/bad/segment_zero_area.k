$ expect: segment_zero_area.k:41:1: error: *SET_SEGMENT field N1: segment set 4: the segment 1 2 2 1 has zero area (coincident nodes or nodes in a line)
*KEYWORD
*CONTROL_TERMINATION
       1.0
*NODE
       1             0.0             0.0             0.0
       2             1.0             0.0             0.0
       3             1.0             1.0             0.0
       4             0.0             1.0             0.0
       5             0.0             0.0             1.0
       6             1.0             0.0             1.0
       7             1.0             1.0             1.0
       8             0.0             1.0             1.0
      11            -1.0            -1.0            -0.1
      12             2.0            -1.0            -0.1
      13             2.0             2.0            -0.1
      14            -1.0             2.0            -0.1
*SECTION_SOLID
         1         1
*MAT_ELASTIC
         1    1.0E-6    1.0E+5       0.3
*PART
block
         1         1         1
*ELEMENT_SOLID
       1       1
       1       2       3       4       5       6       7       8
*SECTION_SHELL
         2         2
       0.1
*MAT_RIGID
         2    1.0E-6    1.0E+5       0.3
         1         7         7
*PART
plane
         2         2         2
*ELEMENT_SHELL
      10       2      11      12      13      14
*SET_SEGMENT
         4
         1         2         2         1
*CONTACT_AUTOMATIC_NODES_TO_SURFACE
         1         4         3         0
       0.0       0.0
       1.0       1.0
*END
