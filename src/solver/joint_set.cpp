#include "joint_set.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "neckdyn/materials/discrete.hpp"
#include "neckdyn/errors.hpp"

namespace neckdyn {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

joint::Mat3 to_array(const Matrix3d& m) {
  joint::Mat3 a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = m(i, j);
  return a;
}

joint::Vec3 to_array(const Vector3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

JointSet::JointSet(const Model& model, const RigidSet& rigids) {
  for (const BeamElement& el : model.beams) {
    const Part& part = model.parts[el.part];
    const Mat119& mat = std::get<Mat119>(model.materials[part.material].data);
    const SectionBeam& sec = model.beam_sections[part.section_beam];
    const int a = rigids.body_of(el.n1), b = rigids.body_of(el.n2);
    if (a < 0 || b < 0 || a == b)
      throw SetupError(fmt::format("{}:{}: *ELEMENT_BEAM {}: a 6-DOF joint must connect two different rigid "
                                   "bodies (node {} is {}, node {} is {})",
                                   el.loc.file, el.loc.line, el.id, model.node_ids[el.n1],
                                   a < 0 ? std::string("on no rigid body") : fmt::format("on body {}", rigids.id(a)),
                                   model.node_ids[el.n2],
                                   b < 0 ? std::string("on no rigid body") : fmt::format("on body {}", rigids.id(b))));
    joint::JointCurves c;
    for (int k = 0; k < 6; ++k) {
      c.load[k] = mat.load[k] >= 0 ? &model.curves[mat.load[k]] : nullptr;
      c.damping[k] = mat.damping[k] >= 0 ? &model.curves[mat.damping[k]] : nullptr;
    }
    curves_.push_back(c);
    joint::Mat3 q{};
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) q[i][j] = el.axes0[j][i];  // columns r, s, t
    q0_.push_back(q);
    triad_.push_back(sec.scoor < 0 ? 0.0 : sec.scoor > 0 ? 1.0 : 0.5);
    n1_.push_back(el.n1);
    n2_.push_back(el.n2);
    body_a_.push_back(a);
    body_b_.push_back(b);
    X1_.push_back(model.node_x[el.n1]);
    X2_.push_back(model.node_x[el.n2]);
  }
  force_.assign(6 * n1_.size(), 0.0);
  energy_.assign(n1_.size(), 0.0);
  dof_.assign(n1_.size(), {});
  res_.assign(n1_.size(), {});
}

double JointSet::compute(const double* x, const double* v, const RigidSet& rigids,
                         std::vector<Vector3d>& moments, int32_t& dt_elem) {
  double dt_min = std::numeric_limits<double>::infinity();
  dt_elem = -1;
  for (int e = 0; e < size(); ++e) {
    const int a = body_a_[e], b = body_b_[e];
    const rigid::RigidState& sa = rigids.state(a);
    const rigid::RigidState& sb = rigids.state(b);
    joint::JointInput in;
    in.q0 = q0_[e];
    in.ra = to_array(Matrix3d(sa.R * rigids.body(a).R0.transpose()));
    in.rb = to_array(Matrix3d(sb.R * rigids.body(b).R0.transpose()));
    for (int d = 0; d < 3; ++d) {
      in.x1[d] = x[3 * n1_[e] + d];
      in.x2[d] = x[3 * n2_[e] + d];
      in.v1[d] = v[3 * n1_[e] + d];
      in.v2[d] = v[3 * n2_[e] + d];
    }
    in.X1 = X1_[e];
    in.X2 = X2_[e];
    in.wa = to_array(sa.w);
    in.wb = to_array(sb.w);
    in.triad = triad_[e];
    const joint::JointResult r = joint::joint6dof(in, curves_[e]);
    // Stored energy / dissipation: trapezoidal work of the resultants on their DOFs (both start
    // at zero in the reference state).
    for (int k = 0; k < 6; ++k) energy_[e] += 0.5 * (res_[e][k] + r.resultant[k]) * (r.dof[k] - dof_[e][k]);
    dof_[e] = r.dof;
    res_[e] = r.resultant;
    double* f = &force_[6 * static_cast<size_t>(e)];
    for (int d = 0; d < 3; ++d) {
      f[d] = r.force1[d];
      f[3 + d] = r.force2[d];
    }
    moments[a] += Vector3d(r.moment_a[0], r.moment_a[1], r.moment_a[2]);
    moments[b] += Vector3d(r.moment_b[0], r.moment_b[1], r.moment_b[2]);
    // Stable step: translations with the reduced effective mass of the bodies at the joint
    // nodes, 1 / (1/m + r^2 / I_min) per body (r: from the body's centre to its joint node; a
    // force there also turns the body, which makes it lighter than m), rotations with the
    // reduced smallest principal inertia; the stiffest DOF (largest curve slope) of each kind.
    const double ia = rigids.body(a).Ib.minCoeff(), ib = rigids.body(b).Ib.minCoeff();
    auto effective_mass = [&](int body, const rigid::RigidState& s, int32_t node, double i_min) {
      const Vector3d r = Vector3d(x[3 * node], x[3 * node + 1], x[3 * node + 2]) - s.x;
      return i_min > 0.0 ? 1.0 / (1.0 / rigids.mass(body) + r.squaredNorm() / i_min) : rigids.mass(body);
    };
    const double ma = effective_mass(a, sa, n1_[e], ia), mb = effective_mass(b, sb, n2_[e], ib);
    const double m_red = ma * mb / (ma + mb), i_red = ia * ib / (ia + ib);
    for (int k = 0; k < 6; ++k) {
      const double inertia = k < 3 ? m_red : i_red;
      const double step = discrete::critical_time_step(inertia, r.stiffness_max[k], r.damping_max[k]);
      if (step < dt_min) {
        dt_min = step;
        dt_elem = e;
      }
    }
  }
  return dt_min;
}

}  // namespace neckdyn
