#!/usr/bin/env python3
"""Fits the CMM muscle's Ogden + Prony material to *MAT_QUASILINEAR_VISCOELASTIC (*MAT_176) and
writes materials/muscles_cmm_qlv.k and cases/frontal_15g_cmm_active_qlv.k.

The QLV elastic response (docs/theory.md, "Quasi-linear viscoelasticity") is the tensor
polynomial S_bar = sum_i C_i E_bar^i of the isochoric Green strain, projected to its isochoric
part. Both it and the isochoric Ogden law are isotropic functions of the principal stretches:
a principal Kirchhoff stress lambda^2 p(e) with e = (lambda^2 - 1)/2, up to a pressure. The
Ogden law gives tau_i = sum_j mu_j lambda_i^alpha_j up to a pressure, so the polynomial is
fitted to

    p(e) = (g(lambda) - g(1)) / lambda^2,   g(lambda) = sum_j mu_j lambda^alpha_j,

over the principal isochoric strains the muscles reach (e in [E_LO, E_HI]); fitting the principal
function fits every deformation mode at once. p(0) = 0 and p'(0) = sum mu alpha = 2 G0, so C1 =
2 G0 (small-strain shear modulus C1/2 = G0). The Prony terms become the reduced relaxation
function with FORM = 1 (the stress relaxes to the elastic response, as the Ogden + Prony law
relaxes to the Ogden law): G_k = G_i / G0, beta_k = beta_i, so that the instantaneous
small-strain shear modulus is G0 + sum G_i in both. Standard library only (no numpy).
"""
import math
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# The KTH muscle (materials/muscles_cmm.k): Ogden mu / alpha, PR 0.49.
MU = (28643.0, 172000.0)
ALPHA = (12.0, 0.5)
PR = 0.49
G0 = 0.5 * sum(m * a for m, a in zip(MU, ALPHA))
K = 2.0 * G0 * (1.0 + PR) / (3.0 * (1.0 - 2.0 * PR))
E_LO, E_HI = -0.3, 0.9  # principal isochoric Green strains: stretch 0.63 .. 1.67
DEGREE = 6


def g(lam):
    return sum(m * lam ** a for m, a in zip(MU, ALPHA))


def p_target(e):
    lam = math.sqrt(1.0 + 2.0 * e)
    return (g(lam) - g(1.0)) / (lam * lam)


def solve(a, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        piv = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[piv] = m[piv], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in reversed(range(n)):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def fit():
    # C1 = 2 G0 exactly (the small-strain modulus); C2..C6 by weighted least squares on the rest,
    # the weight 1 / (|p| + 2 G0 * 0.02) so that the error is relative where the stress is large.
    c1 = 2.0 * G0
    pts = [E_LO + (E_HI - E_LO) * i / 600 for i in range(601)]
    rows, rhs = [], []
    for e in pts:
        w = 1.0 / (abs(p_target(e)) + 2.0 * G0 * 0.02)
        rows.append([w * e ** k for k in range(2, DEGREE + 1)])
        rhs.append(w * (p_target(e) - c1 * e))
    n = DEGREE - 1
    ata = [[sum(r[i] * r[j] for r in rows) for j in range(n)] for i in range(n)]
    atb = [sum(r[i] * y for r, y in zip(rows, rhs)) for i in range(n)]
    return [c1] + solve(ata, atb)


def p_fit(c, e):
    return sum(ci * e ** (i + 1) for i, ci in enumerate(c))


def report(c):
    """Largest error of the uniaxial stress difference tau_1 - tau_2 against Ogden's."""
    worst = 0.0
    for i in range(0, 101):
        lam = 0.75 + 0.85 * i / 100  # 0.75 .. 1.6
        l2 = 1.0 / math.sqrt(lam)
        og = g(lam) - g(l2)
        q = lam * lam * p_fit(c, (lam * lam - 1) / 2) - l2 * l2 * p_fit(c, (l2 * l2 - 1) / 2)
        worst = max(worst, abs(q - og) / max(abs(og), 2.0 * G0 * 0.02))
    return worst


def prony_rows(text):
    """(G_i, beta_i) of the first *MAT_OGDEN_RUBBER block, its parameters resolved."""
    params = dict(re.findall(r"^R (CMG\d)\s+([0-9.eE+-]+)\*PRONYS", text, re.M))
    block = text.split("*MAT_OGDEN_RUBBER_TITLE", 2)[1].splitlines()[5:10]
    rows = []
    for line in block:
        name, beta = line[:10].strip().lstrip("&"), float(line[10:20])
        rows.append((float(params[name]), beta))
    return rows


def main():
    c = fit()
    src = (ROOT / "materials/muscles_cmm.k").read_text()
    rows = prony_rows(src)
    gk = [(gi / G0, beta) for gi, beta in rows]
    err = report(c)
    print(f"G0 {G0:.6g} Pa, K {K:.6g} Pa")
    print("C1..C6:", " ".join(f"{x:.6g}" for x in c))
    print("G_k/beta_k:", ", ".join(f"{a:.6g}/{b:.6g}" for a, b in gk))
    print(f"uniaxial stress difference vs Ogden, stretch 0.75..1.6: max error {100 * err:.2f} % "
          "(relative, floor 2 % of 2 G0)")

    def f10(x):
        # The most digits that fit a 10-character field with a space before them (1.2345E6).
        for prec in range(9, 0, -1):
            s = f"{x:.{prec}g}"
            if "e" in s:
                mant, ex = s.split("e")
                s = f"{mant}E{int(ex)}"
            if len(s) <= 9:
                return s.rjust(10)
        raise ValueError(x)

    out = ["$ Generated by scripts/fit_qlv_muscle.py -- do not edit: edit the script and rerun.",
           "$ CMM muscle solids as *MAT_QUASILINEAR_VISCOELASTIC (FORM 1), fitted to the Ogden + Prony",
           "$ muscle of materials/muscles_cmm.k (KTH: mu 28643 / 172000 Pa, alpha 12 / 0.5, five Prony terms):",
           "$ C1..C6 to the principal Ogden stress function, G_k = G_i / G0 (docs/model/cmm.md, 'QLV variant').",
           f"$ Max error of the uniaxial stress difference, stretch 0.75 .. 1.6: {100 * err:.2f} %."]
    # The section and hourglass cards of the Ogden file, unchanged.
    out.append(src[src.index("*SECTION_SOLID_TITLE"):src.index("*MAT_OGDEN_RUBBER_TITLE")].rstrip())
    blocks = re.findall(r"\*MAT_OGDEN_RUBBER_TITLE\n(.*)\n\s*(\d+)\s", src)
    for title, mid in blocks:
        out.append("*MAT_QUASILINEAR_VISCOELASTIC_TITLE")
        out.append(title)
        out.append(f"{int(mid):>10}" + f10(1060.0) + f10(K) + f"{0:>10}{0:>10}")
        out.append(" " * 70 + f"{1:>10}")
        pairs = gk + [(0.0, 0.0)] * (12 - len(gk))
        for card in range(3):
            out.append("".join(f10(a) + f10(b) if a > 0 else " " * 20 for a, b in pairs[4 * card:4 * card + 4]).rstrip())
        out.append("".join(f10(x) for x in c))
    (ROOT / "materials/muscles_cmm_qlv.k").write_text("\n".join(out) + "\n")

    case = (ROOT / "cases/frontal_15g_cmm_active.k").read_text()
    case = case.replace("neck model: frontal 15 g (NBDL volunteer T1 input), CMM, active muscles",
                        "neck model: frontal 15 g (NBDL volunteer T1 input), CMM with QLV muscle solids, active muscles")
    case = case.replace("$ Written by cases/make_cases.py.",
                        "$ Written by scripts/fit_qlv_muscle.py from cases/frontal_15g_cmm_active.k: the muscle solids\n"
                        "$ are *MAT_QUASILINEAR_VISCOELASTIC (materials/muscles_cmm_qlv.k), all else the same.\n$")
    assert "../materials/muscles_cmm.k" in case
    case = case.replace("../materials/muscles_cmm.k", "../materials/muscles_cmm_qlv.k")
    (ROOT / "cases/frontal_15g_cmm_active_qlv.k").write_text(case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
