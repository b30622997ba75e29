// The patch test on a distorted mesh under an affine velocity field, and
// objectivity (a stretched element rotated rigidly by 90 degrees).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference.hpp"

namespace {

using namespace ver;

struct Form {
  int elform;
  bool wedge;
};
std::string form_name(const Form& f) { return f.wedge ? "wedge" : "elform" + std::to_string(f.elform); }

// ---------------------------------------------------------------------------------------------
class Patch : public ::testing::TestWithParam<Form> {};

TEST_P(Patch, AffineVelocityOnDistortedMesh) {
  const Form f = GetParam();
  const MatRef mat = muscle(0.495);
  const double h = 0.01;
  Mesh m = block(3, 3, 3, 3 * h, 3 * h, 3 * h, [&](int, int, int) { return std::make_pair(1, f.wedge); });
  // Distort the 8 interior nodes by up to +-0.2 h in each direction.
  for (int k = 1; k <= 2; ++k)
    for (int j = 1; j <= 2; ++j)
      for (int i = 1; i <= 2; ++i) {
        auto& X = m.X[m.nid(i, j, k) - 1];
        X[0] += 0.4 * h * (((i * 7 + j * 13 + k * 5) % 11) / 10.0 - 0.5);
        X[1] += 0.4 * h * (((i * 3 + j * 11 + k * 17) % 13) / 12.0 - 0.5);
        X[2] += 0.4 * h * (((i * 19 + j * 5 + k * 3) % 7) / 6.0 - 0.5);
      }
  Eigen::Matrix3d A;
  A << 25.0, 8.0, -5.0, 4.0, -15.0, 6.0, -6.0, 10.0, 18.0;  // 1/s
  const int ncyc = 200;
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, f.elform);
  d.ogden(1, mat);
  d.no_bulk_viscosity();
  d.termination(1.0, ncyc);
  d.curve(1, {0.0, 1.0}, {1.0, 1.0});
  std::vector<int64_t> interior;
  for (int64_t id = 1; id <= static_cast<int64_t>(m.X.size()); ++id) {
    const Eigen::Vector3d X(m.X[id - 1][0], m.X[id - 1][1], m.X[id - 1][2]);
    const Eigen::Vector3d v = A * X;
    d.initial_velocity_node(id, v(0), v(1), v(2));
    const auto [i, j, k] = m.ijk(id);
    const bool inner = i > 0 && i < 3 && j > 0 && j < 3 && k > 0 && k < 3;
    if (inner) {
      interior.push_back(id);
      continue;
    }
    for (int dof = 1; dof <= 3; ++dof) d.motion_node(id, dof, 0, 1, v(dof - 1));
  }
  SimRun r(d.write("patch_" + form_name(f)));
  while (!r.sim->finished()) r.sim->step();
  ASSERT_EQ(r.sim->cycle(), ncyc);
  const double t = r.sim->time();
  const Eigen::Matrix3d F = Eigen::Matrix3d::Identity() + t * A;
  const Eigen::Matrix3d sref = cauchy(mat, F);
  double smax = 0, serr = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) smax = std::max(smax, std::fabs(sref(a, b)));
  for (const Elem& e : m.elems) {
    const Eigen::Matrix3d s = voigt_to_mat(r.elem(e.id).stress);
    serr = std::max(serr, (s - sref).cwiseAbs().maxCoeff());
  }
  double umax = 0, xerr = 0;
  for (int64_t id = 1; id <= static_cast<int64_t>(m.X.size()); ++id) {
    const Eigen::Vector3d X(m.X[id - 1][0], m.X[id - 1][1], m.X[id - 1][2]);
    umax = std::max(umax, (t * A * X).cwiseAbs().maxCoeff());
  }
  for (int64_t id : interior) {
    const Eigen::Vector3d X(m.X[id - 1][0], m.X[id - 1][1], m.X[id - 1][2]);
    xerr = std::max(xerr, (r.x(id) - F * X).cwiseAbs().maxCoeff());
  }
  std::printf("[patch %s] t %.4e, det F %.4f, stress rel err %.2e (|sigma| %.3e), interior position rel err %.2e\n",
              form_name(f).c_str(), t, F.determinant(), serr / smax, smax, xerr / umax);
  EXPECT_LT(serr, 1e-10 * smax);
  EXPECT_LT(xerr, 1e-10 * umax);
}

INSTANTIATE_TEST_SUITE_P(Verification, Patch, ::testing::Values(Form{1, false}, Form{2, false}, Form{2, true}),
                         [](const auto& info) { return form_name(info.param); });

// ---------------------------------------------------------------------------------------------
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double th) {
  return Eigen::AngleAxisd(th, axis.normalized()).toRotationMatrix();
}

class Objectivity : public ::testing::TestWithParam<Form> {};

TEST_P(Objectivity, StretchThenRigidRotation) {
  const Form f = GetParam();
  const MatRef mat = muscle(0.495);
  const double L = 0.01;
  Mesh m = block(1, 1, 1, L, L, L, [&](int, int, int) { return std::make_pair(1, f.wedge); });
  Eigen::Matrix3d Uf;
  Uf << 1.3, 0.1, 0.0, 0.1, 0.9, 0.05, 0.0, 0.05, 1.1;
  const Eigen::Vector3d axis(1.0, 2.0, 2.0);
  const double t1 = 0.005, th = 0.001, t2 = t1 + th + 0.010, t_end = t2 + 0.001;
  auto U_at = [&](double t) {
    return Eigen::Matrix3d(Eigen::Matrix3d::Identity() + smooth5(t / t1) * (Uf - Eigen::Matrix3d::Identity()));
  };
  auto R_at = [&](double t) { return rotation(axis, 0.5 * M_PI * smooth5((t - t1 - th) / (t2 - t1 - th))); };
  std::vector<double> ta;
  for (int q = 0; q <= 50; ++q) ta.push_back(t1 * q / 50);
  for (int q = 0; q <= 200; ++q) ta.push_back(t1 + th + (t2 - t1 - th) * q / 200);
  ta.push_back(10.0);
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, f.elform);
  d.ogden(1, mat);
  d.no_bulk_viscosity();
  d.termination(t_end);
  int lcid = 1;
  for (int64_t id = 1; id <= 8; ++id) {
    const Eigen::Vector3d X(m.X[id - 1][0], m.X[id - 1][1], m.X[id - 1][2]);
    for (int dof = 0; dof < 3; ++dof) {
      std::vector<double> u;
      for (double t : ta) u.push_back((R_at(t) * U_at(t) * X - X)(dof));
      d.curve(lcid, ta, u);
      d.motion_node(id, dof + 1, 2, lcid, 1.0);
      ++lcid;
    }
  }
  SimRun r(d.write("objectivity_" + form_name(f)));
  Eigen::Matrix3d s_stretched = Eigen::Matrix3d::Zero();
  while (!r.sim->finished()) {
    r.sim->step();
    if (r.sim->time() <= t1 + th) s_stretched = voigt_to_mat(r.elem(1).stress);
  }
  const Eigen::Matrix3d R = rotation(axis, 0.5 * M_PI);
  const Eigen::Matrix3d s_ref = cauchy(mat, Uf);
  const double scale = s_ref.cwiseAbs().maxCoeff();
  for (const Elem& e : m.elems) {
    const Eigen::Matrix3d s_final = voigt_to_mat(r.elem(e.id).stress);
    const double err_rot = (s_final - R * s_stretched * R.transpose()).cwiseAbs().maxCoeff() / scale;
    const double err_ref = (s_final - R * s_ref * R.transpose()).cwiseAbs().maxCoeff() / scale;
    std::printf("[objectivity %s] element %lld: |sigma_final - R sigma_stretched R^T| / |sigma| = %.2e, "
                "vs closed form %.2e\n", form_name(f).c_str(), static_cast<long long>(e.id), err_rot, err_ref);
    EXPECT_LT(err_rot, 1e-6);
    EXPECT_LT(err_ref, 1e-6);
  }
  const double err_s = (s_stretched - s_ref).cwiseAbs().maxCoeff() / scale;
  EXPECT_LT(err_s, 1e-6) << "stretched state vs closed form";
}

INSTANTIATE_TEST_SUITE_P(Verification, Objectivity, ::testing::Values(Form{1, false}, Form{2, false}, Form{2, true}),
                         [](const auto& info) { return form_name(info.param); });

}  // namespace
