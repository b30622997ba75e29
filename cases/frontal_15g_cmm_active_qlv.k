*KEYWORD
*TITLE
neck model: frontal 15 g (NBDL volunteer T1 input), CMM with QLV muscle solids, active muscles
$ Written by scripts/fit_qlv_muscle.py from cases/frontal_15g_cmm_active.k: the muscle solids
$ are *MAT_QUASILINEAR_VISCOELASTIC (materials/muscles_cmm_qlv.k), all else the same.
$ Units: m, kg, s, N, Pa. Axes: x forward, y left, z up.
$ Variant: continuum muscle model (Ogden + Prony solids + Hill springs).
$ Muscles: activated after the reflex delay (materials/activation.csv).
$ Parameters for sweeps: ENDT end time, PULSE scale on the T1 pulse, DT2MS mass scaling (< 0:
$ minimum step / TSSFAC, 0 = off), GRAV gravity (m/s^2,
$ 0 = off: the decks start from the undeformed neutral posture, with no muscle tone to hold
$ the head against gravity), plus those of the included decks (docs/model.md, Parameters).
$NECKDYN CORRIDORS ../tests/data/nbdl_15g_head_corridors.csv
*PARAMETER
R ENDT          0.25
R PULSE          1.0
R GRAV           0.0
R DTOUT        0.001
R DTPLOT        0.01
R DT2MS     -1.5e-05
*INCLUDE
../materials/skeleton.k
*INCLUDE
../meshes/skeleton.k
*INCLUDE
../materials/muscles_hill.k
*INCLUDE
../meshes/muscles_hill.k
*INCLUDE
../materials/muscles_cmm_qlv.k
*INCLUDE
../meshes/muscles_cmm.k
*INCLUDE
../materials/muscles_cmm_springs.k
*INCLUDE
../meshes/muscles_cmm_springs.k
*INCLUDE
../materials/activation/frontal_15g_active.k
*INCLUDE
pulses/frontal_15g.k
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
      9901         0       1.0     &GRAV
                 0.0                 1.0
                10.0                 1.0
*LOAD_BODY_Z
$#    lcid        sf
      9901       1.0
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
