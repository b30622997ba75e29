// Quasi-static uniaxial tension of the muscle Ogden law (10 mm cube,
// symmetry BCs, lateral faces free), single element and 4x4x4 block, ELFORM 1, 2 and wedges,
// against the incompressible closed form (PR 0.4999) and an own compressible solution (PR 0.495).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/materials/ogden.hpp"
#include "reference.hpp"

namespace {

using namespace ver;

struct UniCase {
  int n;        // elements per edge
  int elform;   // 1 or 2 (hexes)
  bool wedge;   // each hex split into two wedges
  double pr;
};

std::string case_name(const UniCase& c) {
  char b[96];
  std::snprintf(b, sizeof b, "n%d_%s_pr%g", c.n, c.wedge ? "wedge" : (c.elform == 1 ? "elform1" : "elform2"), c.pr);
  return b;
}

// Reaction on the pulled face: sum of the element nodal forces there, recomputed with the
// element kernel at the solver's current positions (the Simulation API exposes no reaction).
double pulled_face_reaction(const SimRun& r, const Mesh& m, int elform) {
  const neckdyn::Model& model = r.model;
  const auto& mat = std::get<neckdyn::MatOgden>(model.materials[0].data);
  std::vector<double> X(3 * model.node_x.size());
  for (size_t i = 0; i < model.node_x.size(); ++i)
    for (int d = 0; d < 3; ++d) X[3 * i + d] = model.node_x[i][d];
  std::vector<neckdyn::SolidBatchInit> inits(2);
  inits[0].form = elform == 2 ? neckdyn::SolidFormulation::HexSelectiveReduced : neckdyn::SolidFormulation::Hex1Point;
  inits[1].form = neckdyn::SolidFormulation::WedgeSelectiveReduced;
  for (auto& in : inits) {
    in.mat = neckdyn::make_ogden_params(mat);  // parameter translation only
    in.bv.q1 = in.bv.q2 = 0.0;
    in.hg.qm = 0.0;
  }
  for (size_t s = 0; s < model.solids.size(); ++s) {
    auto& in = inits[model.solids[s].shape == neckdyn::SolidShape::Wedge6 ? 1 : 0];
    in.element.push_back(static_cast<int32_t>(s));
    in.conn.push_back(model.solids[s].nodes);
  }
  std::vector<uint8_t> pulled(model.node_x.size(), 0);
  for (int64_t id : m.nodes_where([&](int i, int, int) { return i == m.nx; })) pulled[r.node(id)] = 1;
  std::vector<double> vzero(X.size(), 0.0);
  double fx = 0;
  for (auto& in : inits) {
    if (in.element.empty()) continue;
    neckdyn::SolidBatch B(in, X.data());
    B.compute(r.sim->x().data(), vzero.data(), 0.0);
    for (int r = 0; r < B.force_rows(); ++r)  // the batch's node-force rows, as the solver sums them
      if (pulled[B.force_row_node(r)]) fx += B.force_row(r)[0];
  }
  return -fx;  // the elements pull the face back; the reaction is the applied force
}

class Uniaxial : public ::testing::TestWithParam<UniCase> {};

TEST_P(Uniaxial, OgdenMuscleAgainstClosedForm) {
  const UniCase uc = GetParam();
  const MatRef mat = muscle(uc.pr);
  const double L = 0.01;
  const int n = uc.n;
  Mesh m = block(n, n, n, L, L, L, [&](int, int, int) { return std::make_pair(1, uc.wedge); });

  // Pull: v(t) = V smooth5(t/ts) then constant; stretch 1 -> 1.505 at T.
  const double T = 0.030, ts = 0.005;
  const double uend = 0.505 * L;
  const double V = uend / (T - 0.5 * ts);
  const double h = L / n;
  const double dknot = 0.5 * h / mat.c_dil();
  std::vector<double> ta, ua;
  const int nk = static_cast<int>(std::ceil(ts / dknot));
  for (int q = 0; q <= nk; ++q) {
    const double t = ts * q / nk;
    ta.push_back(t);
    ua.push_back(V * ts * smooth5_int(t / ts));
  }
  ta.push_back(2 * T);
  ua.push_back(V * (2 * T - 0.5 * ts));

  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, uc.elform);
  d.ogden(1, mat);
  d.no_bulk_viscosity();
  d.termination(T);
  d.curve(1, ta, ua);
  d.node_set(1, m.nodes_where([&](int i, int, int) { return i == 0; }));
  d.node_set(2, m.nodes_where([&](int, int j, int) { return j == 0; }));
  d.node_set(3, m.nodes_where([&](int, int, int k) { return k == 0; }));
  d.node_set(4, m.nodes_where([&](int i, int, int) { return i == n; }));
  d.spc_set(1, true, false, false);
  d.spc_set(2, false, true, false);
  d.spc_set(3, false, false, true);
  d.motion_set(4, 1, 2, 1, 1.0);
  SimRun r(d.write("uniaxial_" + case_name(uc)));

  const int64_t probe = m.nid(n, 0, 0);
  std::vector<double> targets;
  for (int q = 1; q <= 10; ++q) targets.push_back(1.0 + 0.05 * q);
  size_t next = 0;
  double worst_el = 0, worst_inc = 0, worst_cauchy = 0, worst_reac = 0, worst_inertia = 0;
  while (!r.sim->finished() && next < targets.size()) {
    r.sim->step();
    const double lam = r.x(probe)(0) / L;
    if (lam < targets[next]) continue;
    ++next;
    // Element-based nominal stress P = sigma_xx * lambda_y * lambda_z (per element, averaged).
    double Pel = 0, sxx = 0, slat = 0, nel = 0;
    for (const Elem& e : m.elems) {
      const auto st = r.elem(e.id).stress;
      const auto l = cell_stretch(r, m, e.cell);
      Pel += st[0] * l[1] * l[2];
      sxx += st[0];
      slat += 0.5 * (st[1] + st[2]);
      nel += 1;
    }
    Pel /= nel;
    sxx /= nel;
    slat /= nel;
    const double Preac = pulled_face_reaction(r, m, uc.elform) / (L * L);
    const double Pinc = nominal_incompressible(mat, lam);
    const double Pcomp = nominal_compressible(mat, lam);
    const double Scomp = cauchy_uniaxial(mat, lam);
    const double e_inertia = std::fabs(slat / sxx);
    worst_inertia = std::max(worst_inertia, e_inertia);
    // Inertia must be negligible for a quasi-static comparison.
    EXPECT_LT(e_inertia, 1e-3) << "lambda " << lam << ": mean lateral stress " << slat << " vs sigma_xx " << sxx;
    // Own compressible solution (PR 0.495, and 0.4999 too): nominal and Cauchy within 1 %.
    EXPECT_NEAR(Pel, Pcomp, 0.01 * Pcomp) << "lambda " << lam;
    EXPECT_NEAR(sxx, Scomp, 0.01 * Scomp) << "lambda " << lam;
    EXPECT_NEAR(Preac, Pcomp, 0.01 * Pcomp) << "lambda " << lam << " (reaction)";
    worst_el = std::max(worst_el, std::fabs(Pel / Pcomp - 1));
    worst_reac = std::max(worst_reac, std::fabs(Preac / Pcomp - 1));
    if (uc.pr > 0.499) {
      // Incompressible closed form: P and Cauchy = lambda P within 1 %.
      EXPECT_NEAR(Pel, Pinc, 0.01 * Pinc) << "lambda " << lam;
      EXPECT_NEAR(Preac, Pinc, 0.01 * Pinc) << "lambda " << lam << " (reaction)";
      EXPECT_NEAR(sxx, lam * Pinc, 0.01 * lam * Pinc) << "lambda " << lam;
      worst_inc = std::max(worst_inc, std::fabs(Pel / Pinc - 1));
      worst_cauchy = std::max(worst_cauchy, std::fabs(sxx / (lam * Pinc) - 1));
    }
    std::printf("  %s lam %.4f P_el %.6e P_reac %.6e P_comp %.6e P_inc %.6e sxx %.6e lat/sxx %.1e\n",
                case_name(uc).c_str(), lam, Pel, Preac, Pcomp, Pinc, sxx, e_inertia);
  }
  EXPECT_EQ(next, targets.size()) << "run ended before stretch 1.5";
  std::printf("[uniaxial %s] max rel err: P_el vs own compressible %.2e, P_reac %.2e, P_el vs incompressible %.2e, "
              "sigma vs lambda*P %.2e, inertia %.1e; cycles %lld\n",
              case_name(uc).c_str(), worst_el, worst_reac, worst_inc, worst_cauchy, worst_inertia,
              static_cast<long long>(r.sim->cycle()));

  // Energy balance of a driven run and own energy bookkeeping.
  const neckdyn::Energies en = r.sim->energies();
  EXPECT_LT(std::fabs(en.energy_error), 0.005) << "energy_error " << en.energy_error;
  const double lam = r.x(probe)(0) / L;
  const double q = lateral_stretch(mat, lam);
  const double Wref = energy_density(mat, {lam, q, q}) * L * L * L;
  EXPECT_NEAR(en.internal, Wref, 0.01 * Wref);
  EXPECT_NEAR(r.internal(), Wref, 0.01 * Wref);
  std::printf("[uniaxial %s] energy_error %.2e, IE %.6e vs V0 W(lambda) %.6e, W_ext %.6e\n", case_name(uc).c_str(),
              en.energy_error, en.internal, Wref, en.external_work);
}

INSTANTIATE_TEST_SUITE_P(Verification, Uniaxial,
                         ::testing::Values(UniCase{1, 1, false, 0.4999}, UniCase{1, 2, false, 0.4999},
                                           UniCase{1, 2, true, 0.4999}, UniCase{4, 1, false, 0.4999},
                                           UniCase{4, 2, false, 0.4999}, UniCase{4, 2, true, 0.4999},
                                           UniCase{1, 1, false, 0.495}, UniCase{1, 2, false, 0.495},
                                           UniCase{1, 2, true, 0.495}, UniCase{4, 1, false, 0.495},
                                           UniCase{4, 2, false, 0.495}, UniCase{4, 2, true, 0.495}),
                         [](const auto& info) {
                           std::string s = case_name(info.param);
                           for (char& ch : s)
                             if (ch == '.') ch = 'p';
                           return s;
                         });

}  // namespace
