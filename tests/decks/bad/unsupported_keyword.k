$ expect: unsupported_keyword.k:24:1: error: unsupported keyword *CONTACT_TIED_NODES_TO_SURFACE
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
part one
         1         1         1
*ELEMENT_SOLID
       1       1
       1       2       3       4       5       6       7       8
*CONTACT_TIED_NODES_TO_SURFACE
         0         0         5
*END
