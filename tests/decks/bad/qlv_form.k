$ expect: qlv_form.k:18:71: error: *MAT_QUASILINEAR_VISCOELASTIC field FORM: FORM = -1 is not supported (supported: 0, 1)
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
*MAT_QUASILINEAR_VISCOELASTIC
         1    1.1E-6       5.0
                                                                        -1
       0.6     100.0       0.4    1000.0


    2.0E-2    1.0E-2
*PART
part one
         1         1         1
*ELEMENT_SOLID
       1       1
       1       2       3       4       5       6       7       8
*END
