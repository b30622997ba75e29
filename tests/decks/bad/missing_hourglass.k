$ expect: missing_hourglass.k:20:41: error: *PART field HGID: hourglass 4 is not defined (defined hourglasses: none)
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
*SECTION_SOLID
         1         1
*MAT_ELASTIC
         1    1.0E-6    1.0E+5       0.3
*PART
p
         1         1         1         0         4
*ELEMENT_SOLID
       1       1
       1       2       3       4       5       6       7       8
*END
