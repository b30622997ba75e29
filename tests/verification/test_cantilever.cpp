// Nearly incompressible (PR 0.4999) muscle cantilever, ELFORM 2, uniform body
// load, tip deflection within 5 % of Timoshenko beam theory -- no volumetric locking.
//
// Reference: Timoshenko cantilever under a uniform load q = rho g A,
//   delta = q L^4 / (8 E I) + q L^2 / (2 kappa G A),  E = 3 G0, nu = 0.5, kappa = 5/6,
// L/h = 10 (L = 100 mm, h = 10 mm, width 5 mm). The clamp holds the root face in x and z (plane
// sections stay plane and normal, no vertical motion) and leaves the width free to contract
// (y fixed at one root node only), matching beam theory's clamp without the artificial stiffening
// of a fully fixed incompressible face. A linear static solve of this very mesh (25 x 1 x 2
// selective-reduced hexes; a design calculation, not used here) gives 0.985 x Timoshenko; a fine
// mesh gives 0.994.
//
// Quasi-static value from an explicit run: the load is applied at t = 0 and not damped; for a
// linear system the time average of the response over one period of its first mode is the
// static deflection (the higher modes average out to well below 0.1 %). The period is measured
// from the run itself (the times at which the tip crosses its running mean). With the load
// small (tip deflection 0.5 % of L, strains ~1e-3) the response is linear.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference.hpp"

namespace {

using namespace ver;

double average(const std::vector<double>& t, const std::vector<double>& w, double T) {
  double s = 0;
  for (size_t q = 1; q < t.size() && t[q - 1] < T; ++q) {
    const double t1 = std::min(t[q], T);
    const double w1 = w[q - 1] + (w[q] - w[q - 1]) * (t1 - t[q - 1]) / (t[q] - t[q - 1]);
    s += 0.5 * (w[q - 1] + w1) * (t1 - t[q - 1]);
  }
  return s / T;
}

// Period from the two crossings of level `mean`: upward near T/4, downward near 3T/4.
// T_est guards against high-frequency jitter near the crossings.
double period_from_crossings(const std::vector<double>& t, const std::vector<double>& w, double mean, double T_est) {
  double up = -1, down = -1;
  for (size_t q = 1; q < t.size(); ++q) {
    const double a = w[q - 1] - mean, b = w[q] - mean;
    const double tc = t[q - 1] + (t[q] - t[q - 1]) * a / (a - b);
    if (up < 0 && a < 0 && b >= 0) up = tc;
    else if (up >= 0 && a > 0 && b <= 0 && tc > up + 0.25 * T_est) {
      down = tc;
      break;
    }
  }
  return (up > 0 && down > 0) ? 2.0 * (down - up) : -1.0;
}

// About 1.5e5 cycles of 50 ELFORM 2 elements: the slowest verification test (~40 s on one core).
TEST(Cantilever, NearlyIncompressibleElform2TipDeflection) {
  const MatRef mat = muscle(0.4999);
  const double L = 0.1, h = 0.01, b = 0.005, g = 0.2;
  const int nx = 25, nz = 2;
  Mesh m = block(nx, 1, nz, L, b, h, [](int, int, int) { return std::make_pair(1, false); });
  const double G = mat.G0(), E = 3.0 * G, A = b * h, I = b * h * h * h / 12.0, kappa = 5.0 / 6.0;
  const double q = mat.rho * g * A;
  const double d_bending = q * L * L * L * L / (8 * E * I), d_shear = q * L * L / (2 * kappa * G * A);
  const double d_ref = d_bending + d_shear;
  const double T1_eb = 2 * M_PI / (1.875104 * 1.875104) * L * L * std::sqrt(mat.rho * A / (E * I));
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, 2);
  d.ogden(1, mat);
  d.termination(1.3 * T1_eb);
  d.curve(1, {0.0, 100.0}, {1.0, 1.0});
  d.body_z(1, g);
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.spc_set(1, true, false, true);
  d.spc_node(m.nid(0, 0, 0), false, true, false);
  SimRun r(d.write("cantilever_elform2"));
  const auto tip_nodes = m.nodes_where([&](int i, int, int) { return i == nx; });
  std::vector<double> ts = {0.0}, ws = {0.0};
  while (!r.sim->finished()) {
    r.sim->step();
    double w = 0;
    for (int64_t id : tip_nodes) w -= r.x(id)(2) - m.X[id - 1][2];
    ts.push_back(r.sim->time());
    ws.push_back(w / tip_nodes.size());
  }
  // First estimate of the period from the first maximum, then refine with mean crossings.
  size_t imax = 1;
  for (size_t q = 1; q < ws.size() && ts[q] < 0.8 * T1_eb; ++q)
    if (ws[q] > ws[imax]) imax = q;
  double T = 2.0 * ts[imax];
  double mean = average(ts, ws, T);
  for (int it = 0; it < 3; ++it) {
    const double Tn = period_from_crossings(ts, ws, mean, T);
    ASSERT_GT(Tn, 0.0);
    ASSERT_LE(Tn, ts.back()) << "run too short for one period";
    T = Tn;
    mean = average(ts, ws, T);
  }
  std::printf("[cantilever ELFORM 2, PR 0.4999] static tip deflection %.5e (time average over measured period "
              "%.4e s; Euler-Bernoulli period %.4e s); Timoshenko %.5e (bending %.5e + shear %.5e): ratio %.4f; "
              "peak %.5e; cycles %lld\n",
              mean, T, T1_eb, d_ref, d_bending, d_shear, mean / d_ref, ws[imax], static_cast<long long>(r.sim->cycle()));
  EXPECT_NEAR(mean, d_ref, 0.05 * d_ref);
}

}  // namespace
