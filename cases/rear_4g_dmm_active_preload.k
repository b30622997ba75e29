*KEYWORD
*TITLE
neck model: rear-end 4 g (synthetic half-sine), DMM, active muscles
$ Written by cases/make_cases.py. Units: m, kg, s, N, Pa. Axes: x forward, y left, z up.
$ Variant: discrete muscle model (Hill + passive springs and dampers).
$ Muscles: activated after the reflex delay (materials/activation.csv).
$ Parameters for sweeps: ENDT end time, PULSE scale on the T1 pulse, DT2MS mass scaling (< 0:
$ minimum step / TSSFAC, 0 = off), GRAV gravity (m/s^2,
$ on: the preload phase, an implicit static solve with T1 held, finds the posture in
$ which the passive structures hold the head against gravity, and the pulse starts from
$ there), plus those of the included decks (docs/model.md, Parameters).
*PARAMETER
R ENDT          0.25
R PULSE          1.0
R GRAV          9.81
R DTOUT        0.001
R DTPLOT        0.01
R DT2MS          0.0
*INCLUDE
../materials/skeleton.k
*INCLUDE
../meshes/skeleton.k
*INCLUDE
../materials/muscles_hill.k
*INCLUDE
../meshes/muscles_hill.k
*INCLUDE
../materials/muscles_dmm.k
*INCLUDE
../meshes/muscles_dmm.k
*INCLUDE
../materials/activation/rear_4g_active.k
*INCLUDE
pulses/rear_4g.k
*BOUNDARY_PRESCRIBED_MOTION_RIGID
$ T1 with the shoulder girdle (part 9) follows the pulse in all six dofs (velocities, VAD = 0).
$#     pid       dof       vad      lcid        sf       vid     death     birth
         9         1         0      9001    &PULSE
         9         2         0      9002    &PULSE
         9         3         0      9003    &PULSE
         9         5         0      9004    &PULSE
         9         6         0      9005    &PULSE
         9         7         0      9006    &PULSE
*DEFINE_CURVE_TITLE
gravity (scaled by GRAV)
$#    lcid      sidr       sfa       sfo
      9901         2       1.0     &GRAV
                 0.0                 1.0
                10.0                 1.0
*LOAD_BODY_Z
$#    lcid        sf
      9901       1.0
*CONTROL_DYNAMIC_RELAXATION
$#  nrcyck     drtol    drfctr    drterm    tssfdr    irelal     edttl    idrflg
                                   0.001                                       5
*CONTROL_IMPLICIT_GENERAL
$#  imflag       dt0
         0     0.001
*CONTROL_IMPLICIT_SOLUTION
$#  nsolvr    ilimit    maxref     dctol     ectol
        12        11        15    1.0e-6    1.0e-9
*CONTROL_IMPLICIT_AUTO
$#   iauto    iteopt    itewin
         1        11         5
*CONTROL_TERMINATION
$#  endtim
     &ENDT
*CONTROL_TIMESTEP
$#  dtinit    tssfac      isdo    tslimt     dt2ms
       0.0       0.9         0       0.0    &DT2MS
*DATABASE_GLSTAT
    &DTOUT
*DATABASE_MATSUM
    &DTOUT
*DATABASE_RBDOUT
    &DTOUT
*DATABASE_DEFORC
    &DTOUT
*DATABASE_BINARY_D3PLOT
   &DTPLOT
*END
