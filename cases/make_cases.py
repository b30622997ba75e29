#!/usr/bin/env python3
"""Writes the 16 sled cases cases/<load>_{dmm,cmm}_{passive,active}.k and the gravity-preloaded
DMM variants cases/<load>_dmm_{passive,active}_preload.k (run: python3 make_cases.py).

A case = the model includes (skeleton, Hill muscles, DMM passive springs or CMM solids), an
activation include (passive: a = 0; active: the load case's reflex scheme), a T1 pulse include,
the prescribed T1 motion, controls and outputs. docs/model.md describes the scheme. A preloaded
variant has gravity on (SIDR = 2) and starts from the static equilibrium that an implicit
preload phase finds with T1 held (*CONTROL_DYNAMIC_RELAXATION IDRFLG = 5; docs/model.md,
"Gravity").
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
LOADS = {
    "frontal_15g": ("frontal 15 g (NBDL volunteer T1 input)", 0.25),
    "rear_4g": ("rear-end 4 g (synthetic half-sine)", 0.25),
    "lateral_7g": ("lateral 7 g (synthetic half-sine)", 0.25),
    "oblique_7g": ("oblique 7 g (synthetic half-sine)", 0.25),
    "pmhs_rear_1.8": ("PMHS rear impact 1.8 m/s (Stemper 2004 T1 pulse)", 0.15),
}
# Load cases run with passive muscles only (the specimens of PMHS tests have no muscle activity).
PASSIVE_ONLY = {"pmhs_rear_1.8"}
# Load cases and variants with a gravity-preloaded deck beside the plain one (the CMM's static
# solve does not converge yet: docs/performance.md, "Preload").
PRELOADED = {("frontal_15g", "dmm"), ("rear_4g", "dmm")}
# Volunteer corridors of a load case: report.html draws and rates the run against them
# ($NECKDYN CORRIDORS, docs/keywords.md; relative to cases/).
CORRIDORS = {"frontal_15g": "../tests/data/nbdl_15g_head_corridors.csv",
             "pmhs_rear_1.8": "../tests/data/stemper2004_rear_1.8_corridors.csv"}
VARIANTS = {
    "dmm": ("discrete muscle model (Hill + passive springs and dampers)",
            ["../materials/muscles_dmm.k", "../meshes/muscles_dmm.k"]),
    "cmm": ("continuum muscle model (Ogden + Prony solids + Hill springs)",
            ["../materials/muscles_cmm.k", "../meshes/muscles_cmm.k",
             "../materials/muscles_cmm_springs.k", "../meshes/muscles_cmm_springs.k"]),
}


def case(load, variant, active, preload=False):
    what, endt = LOADS[load]
    vwhat, vfiles = VARIANTS[variant]
    act = f"../materials/activation/{load}_active.k" if active else "../materials/activation/passive.k"
    L = ["*KEYWORD", "*TITLE",
         f"neck model: {what}, {variant.upper()}, {'active' if active else 'passive'} muscles",
         "$ Written by cases/make_cases.py. Units: m, kg, s, N, Pa. Axes: x forward, y left, z up.",
         f"$ Variant: {vwhat}.",
         f"$ Muscles: {'activated after the reflex delay (materials/activation.csv)' if active else 'passive (activation 0)'}.",
         "$ Parameters for sweeps: ENDT end time, PULSE scale on the T1 pulse, DT2MS mass scaling (< 0:",
         "$ minimum step / TSSFAC, 0 = off), GRAV gravity (m/s^2,"]
    if preload:
        L += ["$ on: the preload phase, an implicit static solve with T1 held, finds the posture in",
              "$ which the passive structures hold the head against gravity, and the pulse starts from",
              "$ there), plus those of the included decks (docs/model.md, Parameters)."]
    else:
        L += ["$ 0 = off: the decks start from the undeformed neutral posture, with no muscle tone to hold",
              "$ the head against gravity), plus those of the included decks (docs/model.md, Parameters)."]
    L += ["*PARAMETER"]
    if load in CORRIDORS:
        L.insert(len(L) - 1, f"$NECKDYN CORRIDORS {CORRIDORS[load]}")
    # DT2MS < 0: selective mass scaling with the minimum step TSSFAC |DT2MS| (LS-DYNA); the CMM's
    # most stretched end-plate elements stiffen (Ogden alpha = 12) and would take the step from
    # 14 to 5 us (docs/performance.md: about 4 % of the muscle mass added, head kinematics
    # unchanged to 0.001 in the ratings). 0 = off.
    dt2ms = -1.5e-5 if variant == "cmm" else 0.0
    for name, val in (("ENDT", endt), ("PULSE", 1.0), ("GRAV", 9.81 if preload else 0.0), ("DTOUT", 0.001),
                      ("DTPLOT", 0.01), ("DT2MS", dt2ms)):
        L.append(f"{'R ' + name:<10}{val:>10}")
    for f in ["../materials/skeleton.k", "../meshes/skeleton.k",
              "../materials/muscles_hill.k", "../meshes/muscles_hill.k"] + vfiles + [act, f"pulses/{load}.k"]:
        L += ["*INCLUDE", f]
    L += ["*BOUNDARY_PRESCRIBED_MOTION_RIGID",
          "$ T1 with the shoulder girdle (part 9) follows the pulse in all six dofs (velocities, VAD = 0).",
          "$#     pid       dof       vad      lcid        sf       vid     death     birth"]
    for dof, lcid in zip((1, 2, 3, 5, 6, 7), range(9001, 9007)):
        L.append(f"{9:>10}{dof:>10}{0:>10}{lcid:>10}{'&PULSE':>10}")
    L += ["*DEFINE_CURVE_TITLE", "gravity (scaled by GRAV)",
          "$#    lcid      sidr       sfa       sfo",
          f"{9901:>10}{2 if preload else 0:>10}{'1.0':>10}{'&GRAV':>10}",
          f"{0.0:>20.1f}{1.0:>20.1f}", f"{10.0:>20.1f}{1.0:>20.1f}",
          "*LOAD_BODY_Z", "$#    lcid        sf", f"{9901:>10}{'1.0':>10}"]
    if preload:
        # SIDR = 2: gravity acts in the preload and the transient; the pulse curves (SIDR = 0)
        # hold T1 in the preload. The phase ends at the pseudo-time DRTERM = 1 ms, before any
        # activation onset (the activation curves are evaluated at the pseudo-time).
        L += ["*CONTROL_DYNAMIC_RELAXATION",
              "$#  nrcyck     drtol    drfctr    drterm    tssfdr    irelal     edttl    idrflg",
              f"{'':>10}{'':>10}{'':>10}{'0.001':>10}{'':>10}{'':>10}{'':>10}{5:>10}",
              "*CONTROL_IMPLICIT_GENERAL", "$#  imflag       dt0", f"{0:>10}{'0.001':>10}",
              "*CONTROL_IMPLICIT_SOLUTION", "$#  nsolvr    ilimit    maxref     dctol     ectol",
              f"{12:>10}{11:>10}{15:>10}{'1.0e-6':>10}{'1.0e-9':>10}",
              "*CONTROL_IMPLICIT_AUTO", "$#   iauto    iteopt    itewin", f"{1:>10}{11:>10}{5:>10}"]
    L += [
          "*CONTROL_TERMINATION", "$#  endtim", f"{'&ENDT':>10}",
          "*CONTROL_TIMESTEP", "$#  dtinit    tssfac      isdo    tslimt     dt2ms",
          f"{'0.0':>10}{'0.9':>10}{'0':>10}{'0.0':>10}{'&DT2MS':>10}",
          "*DATABASE_GLSTAT", f"{'&DTOUT':>10}",
          "*DATABASE_MATSUM", f"{'&DTOUT':>10}",
          "*DATABASE_RBDOUT", f"{'&DTOUT':>10}",
          "*DATABASE_DEFORC", f"{'&DTOUT':>10}",
          "*DATABASE_BINARY_D3PLOT", f"{'&DTPLOT':>10}",
          "*END"]
    name = f"{load}_{variant}_{'active' if active else 'passive'}{'_preload' if preload else ''}.k"
    with open(os.path.join(HERE, name), "w") as fh:
        fh.write("\n".join(L) + "\n")
    return name


if __name__ == "__main__":
    for load in LOADS:
        for variant in VARIANTS:
            for active in (False,) if load in PASSIVE_ONLY else (False, True):
                print(case(load, variant, active))
                if (load, variant) in PRELOADED:
                    print(case(load, variant, active, preload=True))
