// Prony-series viscoelasticity in uniaxial tension of a single nearly
// incompressible (PR 0.4999) muscle element: relaxation after a fast stretch and a constant
// stretch rate, against the convolution integral evaluated here by Gauss quadrature.
//
// Reference (incompressible, lateral stretch l^-1/2, sigma_yy = 0 eliminates the pressure):
//   sigma_xx = sum mu (l^a - l^-a/2) + l^2 S_v,xx - l^-1 S_v,yy,
//   S_v,ii(t) = sum_k 2 G_k int_0^t exp(-b_k (t - s)) dE_ii/ds ds,
//   E_xx = (l^2 - 1)/2, E_yy = (1/l - 1)/2,
// along the piecewise-linear l(t) that the deck's displacement curve prescribes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference.hpp"

namespace {

using namespace ver;

struct Path {
  std::vector<double> t, lam;  // piecewise linear
  double at(double s) const {
    if (s <= t.front()) return lam.front();
    if (s >= t.back()) return lam.back();
    size_t q = std::upper_bound(t.begin(), t.end(), s) - t.begin();
    const double w = (s - t[q - 1]) / (t[q] - t[q - 1]);
    return lam[q - 1] + w * (lam[q] - lam[q - 1]);
  }
};

// sigma_xx(t) and its viscous part by quadrature of the closed-form integrand.
std::pair<double, double> reference_stress(const MatRef& m, const Path& p, double t) {
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  double Sxx = 0, Syy = 0;
  for (size_t k = 0; k < m.G.size(); ++k) {
    double hxx = 0, hyy = 0;
    for (size_t q = 0; q + 1 < p.t.size() && p.t[q] < t; ++q) {
      const double a = p.t[q], b = std::min(p.t[q + 1], t);
      const double slope = (p.lam[q + 1] - p.lam[q]) / (p.t[q + 1] - p.t[q]);
      if (slope == 0.0 || b <= a) continue;
      const int sub = 1 + static_cast<int>(m.beta[k] * (b - a) / 0.2);
      for (int u = 0; u < sub; ++u) {
        const double a1 = a + (b - a) * u / sub, b1 = a + (b - a) * (u + 1) / sub;
        for (int g = 0; g < 5; ++g) {
          const double s = 0.5 * (a1 + b1) + 0.5 * (b1 - a1) * gx[g];
          const double w = 0.5 * (b1 - a1) * gw[g] * std::exp(-m.beta[k] * (t - s));
          const double l = p.at(s);
          hxx += w * l * slope;
          hyy += w * (-slope / (2.0 * l * l));
        }
      }
    }
    Sxx += 2.0 * m.G[k] * hxx;
    Syy += 2.0 * m.G[k] * hyy;
  }
  const double l = p.at(t);
  double sel = 0;
  for (size_t j = 0; j < m.mu.size(); ++j) sel += m.mu[j] * (std::pow(l, m.alpha[j]) - std::pow(l, -m.alpha[j] / 2));
  const double sv = l * l * Sxx - Syy / l;
  return {sel + sv, sv};
}

MatRef prony_muscle() {
  MatRef m = muscle(0.4999);
  m.G = {0.5 * m.G0(), 0.3 * m.G0()};
  m.beta = {100.0, 1000.0};
  return m;
}

struct Sample {
  double t, sxx, sdev;  // time, sigma_xx, sigma_xx - sigma_yy
};

std::vector<Sample> run_single(const MatRef& mat, int elform, const Path& p, double endtim,
                               const std::vector<double>& sample_times, const std::string& name) {
  const double L = 0.01;
  Mesh m = block(1, 1, 1, L, L, L, [](int, int, int) { return std::make_pair(1, false); });
  std::vector<double> u;
  for (double l : p.lam) u.push_back(L * (l - 1.0));
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, elform);
  d.ogden(1, mat);
  d.no_bulk_viscosity();
  d.termination(endtim);
  d.curve(1, p.t, u);
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.node_set(2, m.nodes_where([](int, int j, int) { return j == 0; }));
  d.node_set(3, m.nodes_where([](int, int, int k) { return k == 0; }));
  d.node_set(4, m.nodes_where([](int i, int, int) { return i == 1; }));
  d.spc_set(1, true, false, false);
  d.spc_set(2, false, true, false);
  d.spc_set(3, false, false, true);
  d.motion_set(4, 1, 2, 1, 1.0);
  SimRun r(d.write(name));
  std::vector<Sample> out;
  size_t next = 0;
  while (!r.sim->finished() && next < sample_times.size()) {
    r.sim->step();
    if (r.sim->time() < sample_times[next]) continue;
    ++next;
    const auto s = r.elem(1).stress;
    out.push_back({r.sim->time(), s[0], s[0] - s[1]});
  }
  return out;
}

class Prony : public ::testing::TestWithParam<int> {};

TEST_P(Prony, RelaxationAfterFastStretch) {
  const MatRef mat = prony_muscle();
  const int elform = GetParam();
  const double tr = 0.004, lam1 = 1.2, endtim = 0.044;
  const double dknot = 0.5 * 0.01 / mat.c_dil();
  Path p;
  const int nk = static_cast<int>(std::ceil(tr / dknot));
  for (int q = 0; q <= nk; ++q) {
    p.t.push_back(tr * q / nk);
    p.lam.push_back(1.0 + (lam1 - 1.0) * smooth5(static_cast<double>(q) / nk));
  }
  p.t.push_back(1.0);
  p.lam.push_back(lam1);
  const std::vector<double> ts = {0.0041, 0.0045, 0.005, 0.006, 0.008, 0.012, 0.016, 0.024, 0.032, 0.044};
  const auto got = run_single(mat, elform, p, endtim, ts, "prony_relax_ef" + std::to_string(elform));
  ASSERT_EQ(got.size(), ts.size());
  const double sv_peak = std::fabs(reference_stress(mat, p, tr).second);
  for (const Sample& s : got) {
    const auto [sref, svref] = reference_stress(mat, p, s.t);
    const double sel = sref - svref;
    EXPECT_NEAR(s.sxx, sref, 0.01 * std::fabs(sref)) << "t = " << s.t;
    EXPECT_NEAR(s.sdev - sel, svref, 0.01 * sv_peak) << "viscous part, t = " << s.t;
    std::printf("  relax ef%d t %.5f sxx %.6e ref %.6e (rel %.1e)  visc %.6e ref %.6e (/peak %.1e)\n", elform, s.t,
                s.sxx, sref, s.sxx / sref - 1, s.sdev - sel, svref, (s.sdev - sel - svref) / sv_peak);
  }
}

TEST_P(Prony, ConstantStretchRate) {
  const MatRef mat = prony_muscle();
  const int elform = GetParam();
  const double rate = 10.0, ts = 0.001;
  const double dknot = 0.5 * 0.01 / mat.c_dil();
  Path p;
  const int nk = static_cast<int>(std::ceil(ts / dknot));
  for (int q = 0; q <= nk; ++q) {
    const double t = ts * q / nk;
    p.t.push_back(t);
    p.lam.push_back(1.0 + rate * ts * smooth5_int(t / ts));
  }
  p.t.push_back(1.0);
  p.lam.push_back(1.0 + rate * (1.0 - 0.5 * ts));
  std::vector<double> times;  // when the stretch reaches 1.05 ... 1.30
  for (int q = 1; q <= 6; ++q) times.push_back((0.05 * q) / rate + 0.5 * ts);
  const auto got = run_single(mat, elform, p, times.back() * 1.01, times, "prony_rate_ef" + std::to_string(elform));
  ASSERT_EQ(got.size(), times.size());
  for (const Sample& s : got) {
    const auto [sref, svref] = reference_stress(mat, p, s.t);
    EXPECT_NEAR(s.sxx, sref, 0.01 * std::fabs(sref)) << "t = " << s.t;
    std::printf("  rate ef%d t %.5f lam %.4f sxx %.6e ref %.6e (rel %.1e), viscous ref %.6e\n", elform, s.t, p.at(s.t),
                s.sxx, sref, s.sxx / sref - 1, svref);
  }
}

INSTANTIATE_TEST_SUITE_P(Verification, Prony, ::testing::Values(1, 2),
                         [](const auto& info) { return "elform" + std::to_string(info.param); });

}  // namespace
