$ expect: contact_missing_segment_set.k:40:11: error: *CONTACT_AUTOMATIC_NODES_TO_SURFACE field MSID: segment set 9 is not defined (defined segment sets: none)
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
*CONTACT_AUTOMATIC_NODES_TO_SURFACE
         1         9         3         0
       0.0       0.0
       1.0       1.0
*END
