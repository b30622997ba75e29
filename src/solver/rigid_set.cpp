#include "rigid_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

using Eigen::Vector3d;

namespace {

bool is_rigid_part(const Model& m, int p) {
  return std::holds_alternative<MatRigid>(m.materials[m.parts[p].material].data);
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

std::string where(const SourceLoc& loc) { return fmt::format("{}:{}", loc.file, loc.line); }

}  // namespace

RigidSet::RigidSet(const Model& model, const std::vector<double>& X, std::vector<double>& node_mass) {
  const int np = static_cast<int>(model.parts.size());
  const int nn = static_cast<int>(model.node_x.size());
  node_body_.assign(nn, -1);

  // 1. Bodies: rigid parts, merged by *CONSTRAINED_RIGID_BODIES (union-find on part indices),
  //    then one body per nodal rigid body.
  std::vector<int> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  for (const RigidMerge& mg : model.rigid_merges) {
    const int a = find_root(parent, mg.lead), b = find_root(parent, mg.constrained);
    if (a != b) parent[b] = a;
  }
  std::vector<int> body_of_part(np, -1);
  std::vector<std::string> card_of_body;  // where each body was defined, for error messages
  for (int p = 0; p < np; ++p) {
    if (!is_rigid_part(model, p)) continue;
    const int root = find_root(parent, p);
    if (body_of_part[root] < 0) {
      body_of_part[root] = static_cast<int>(ids_.size());
      ids_.push_back(model.parts[root].id);
      names_.push_back(model.parts[root].heading);
      parts_.push_back(root);
      card_of_body.push_back(fmt::format("{}: *PART {}", where(model.parts[root].loc), model.parts[root].id));
    }
    body_of_part[p] = body_of_part[root];
  }
  const int n_part_bodies = static_cast<int>(ids_.size());
  for (const NodalRigidBody& nrb : model.nodal_rigid_bodies) {
    ids_.push_back(nrb.id);
    names_.push_back(fmt::format("nodal rigid body {}", nrb.id));
    parts_.push_back(-1);
    card_of_body.push_back(fmt::format("{}: *CONSTRAINED_NODAL_RIGID_BODY {}", where(nrb.loc), nrb.id));
  }
  const int nb = static_cast<int>(ids_.size());
  if (nb == 0) return;
  nodes_.assign(nb, {});

  auto claim = [&](int32_t node, int b, const SourceLoc& loc) {
    if (node_body_[node] >= 0 && node_body_[node] != b)
      throw SetupError(fmt::format("{}: node {} belongs to rigid body {} and to rigid body {}", where(loc),
                                   model.node_ids[node], ids_[node_body_[node]], ids_[b]));
    if (node_body_[node] < 0) {
      node_body_[node] = b;
      nodes_[b].push_back(node);
    }
  };

  // 2. Mass points of each body: lumped element masses of its rigid parts (unless *PART_INERTIA
  //    gives the part's properties), then the nodal masses of its nodes (deformable elements
  //    attached there and *ELEMENT_MASS), except extra nodes with IFLAG = 0 on a body whose
  //    *PART_INERTIA already includes them (LS-DYNA semantics).
  std::vector<std::vector<Vector3d>> pts(nb);
  std::vector<std::vector<double>> pms(nb);
  // *CONSTRAINED_RIGID_BODIES IFLAG = 1: the merged body keeps the lead's mass properties, so
  // the constrained part contributes neither its elements' masses nor its *PART_INERTIA.
  std::vector<char> keeps_lead(np, 0);
  for (const RigidMerge& mg : model.rigid_merges)
    if (mg.iflag == 1) keeps_lead[mg.constrained] = 1;
  std::vector<int> inertia_of_part(np, -1);
  for (size_t i = 0; i < model.part_inertias.size(); ++i) inertia_of_part[model.part_inertias[i].part] = static_cast<int>(i);

  std::vector<std::vector<std::array<int32_t, 8>>> conn_of_part(np);
  std::vector<std::vector<SolidShape>> shape_of_part(np);
  std::vector<std::vector<int32_t>> solid_of_part(np);  // Model::solids index of each entry
  for (size_t s = 0; s < model.solids.size(); ++s) {
    const SolidElement& el = model.solids[s];
    if (body_of_part[el.part] < 0) continue;
    const int b = body_of_part[el.part];
    const int npe = el.shape == SolidShape::Hex8 ? 8 : 6;
    for (int k = 0; k < npe; ++k) claim(el.nodes[k], b, el.loc);
    conn_of_part[el.part].push_back(el.nodes);
    shape_of_part[el.part].push_back(el.shape);
    solid_of_part[el.part].push_back(static_cast<int32_t>(s));
  }
  for (int p = 0; p < np; ++p) {
    if (body_of_part[p] < 0 || inertia_of_part[p] >= 0 || conn_of_part[p].empty() || keeps_lead[p]) continue;
    const MatRigid& mr = std::get<MatRigid>(model.materials[model.parts[p].material].data);
    const MatElastic as_elastic{mr.rho, mr.E, mr.pr};
    // One batch per shape, only for its volumes and lumped masses.
    for (SolidShape shape : {SolidShape::Hex8, SolidShape::Wedge6}) {
      SolidBatchInit init;
      init.form = shape == SolidShape::Hex8 ? SolidFormulation::Hex1Point : SolidFormulation::WedgeSelectiveReduced;
      init.mat = make_elastic_params(as_elastic);
      for (size_t e = 0; e < conn_of_part[p].size(); ++e)
        if (shape_of_part[p][e] == shape) {
          init.element.push_back(static_cast<int32_t>(e));
          init.conn.push_back(conn_of_part[p][e]);
        }
      if (init.conn.empty()) continue;
      std::optional<SolidBatch> made;
      try {
        made.emplace(init, X.data());
      } catch (const InvalidElementError& e) {
        const SolidElement& el = model.solids[solid_of_part[p][init.element[e.local_element()]]];
        throw SetupError(fmt::format("{}: *ELEMENT_SOLID {} (rigid part {}): negative or zero volume in the "
                                     "reference configuration (check the node order)",
                                     where(el.loc), el.id, model.parts[el.part].id));
      }
      const SolidBatch& batch = *made;
      for (int e = 0; e < batch.size(); ++e)
        for (int k = 0; k < batch.nodes_per_element(); ++k) {
          const int32_t n = batch.nodes(e)[k];
          pts[body_of_part[p]].emplace_back(X[3 * n], X[3 * n + 1], X[3 * n + 2]);
          pms[body_of_part[p]].push_back(batch.node_mass(e));
        }
    }
  }
  std::vector<char> skip_node_mass(nn, 0);
  for (const ExtraNodes& en : model.extra_nodes) {
    const int b = body_of_part[en.part];
    for (int32_t n : en.nodes) {
      claim(n, b, en.loc);
      if (en.iflag == 0 && inertia_of_part[en.part] >= 0) skip_node_mass[n] = 1;
    }
  }
  for (size_t i = 0; i < model.nodal_rigid_bodies.size(); ++i)
    for (int32_t n : model.nodal_rigid_bodies[i].nodes) claim(n, n_part_bodies + static_cast<int>(i), model.nodal_rigid_bodies[i].loc);

  for (int b = 0; b < nb; ++b)
    for (int32_t n : nodes_[b]) {
      if (skip_node_mass[n] || node_mass[n] <= 0.0) continue;
      pts[b].emplace_back(X[3 * n], X[3 * n + 1], X[3 * n + 2]);
      pms[b].push_back(node_mass[n]);
    }

  // 3. Mass properties and the initial state.
  bodies_.reserve(nb);
  for (int b = 0; b < nb; ++b) {
    bool have = false;
    std::string card = card_of_body[b];  // the *PART_INERTIA when it gives the properties
    rigid::RigidMass mp;
    if (!pts[b].empty()) {
      mp = rigid::mass_from_points(pts[b], pms[b]);
      have = mp.m > 0.0;
    }
    for (int p = 0; p < np; ++p) {
      if (body_of_part[p] != b || inertia_of_part[p] < 0 || keeps_lead[p]) continue;
      const PartInertia& pi = model.part_inertias[inertia_of_part[p]];
      Vector3d c(pi.xc, pi.yc, pi.zc);
      if (pi.node >= 0) c = Vector3d(X[3 * pi.node], X[3 * pi.node + 1], X[3 * pi.node + 2]);
      const rigid::RigidMass given =
          rigid::mass_from_part_inertia(pi.tm, c, pi.ixx, pi.ixy, pi.ixz, pi.iyy, pi.iyz, pi.izz);
      mp = have ? rigid::merge(mp, given) : given;
      have = true;
      card = fmt::format("{}: *PART_INERTIA of part {}", where(pi.loc), model.parts[p].id);
    }
    if (!have)
      throw SetupError(fmt::format("{}: rigid body {} ({}) has no mass: give its part elements with density, a "
                                   "*PART_INERTIA, or nodes with mass",
                                   card, ids_[b], names_[b]));
    if (nodes_[b].size() < 3 && mp.I.trace() <= 0.0)
      throw SetupError(fmt::format("{}: rigid body {} ({}) has no rotational inertia (fewer than 3 nodes and "
                                   "no *PART_INERTIA)",
                                   card, ids_[b], names_[b]));
    const std::string problem = rigid::validate(mp);
    if (!problem.empty())
      throw SetupError(fmt::format("{}: rigid body {} ({}): {}", card, ids_[b], names_[b], problem));
    bodies_.push_back(rigid::make_body(mp));
  }

  std::vector<Vector3d> v0(nb, Vector3d::Zero()), w0(nb, Vector3d::Zero());
  for (const PartInertia& pi : model.part_inertias) {
    const int b = body_of_part[pi.part];
    v0[b] = Vector3d(pi.v[0], pi.v[1], pi.v[2]);
    w0[b] = Vector3d(pi.w[0], pi.w[1], pi.w[2]);
  }
  auto body_by_id = [&](int64_t id) {
    for (int b = 0; b < nb; ++b)
      if (ids_[b] == id) return b;
    for (int p = 0; p < np; ++p)
      if (model.parts[p].id == id && body_of_part[p] >= 0) return body_of_part[p];
    return -1;
  };
  for (const InitialVelocityRigid& iv : model.initial_velocities_rigid) {
    const int b = body_by_id(iv.rigid_id);
    if (b < 0) throw SetupError(fmt::format("{}: {} is not a rigid body", where(iv.loc), iv.rigid_id));
    v0[b] = Vector3d(iv.v[0], iv.v[1], iv.v[2]);
    w0[b] = Vector3d(iv.w[0], iv.w[1], iv.w[2]);
  }
  for (int b = 0; b < nb; ++b) states_.push_back(rigid::initial_state(bodies_[b], v0[b], w0[b]));

  prescribed_.assign(nb, {});
  for (size_t i = 0; i < model.prescribed_rigid.size(); ++i) {
    const PrescribedMotionRigid& pm = model.prescribed_rigid[i];
    const int b = pm.part >= 0 ? body_of_part[pm.part] : body_by_id(pm.rigid_id);
    if (b < 0) throw SetupError(fmt::format("{}: {} is not a rigid body", where(pm.loc), pm.rigid_id));
    prescribed_[b].push_back(static_cast<int>(i));
  }

  // 4. Nodes in body coordinates; their masses move into the bodies. For the time step of
  //    discrete elements a body node gets the body's effective translational mass there,
  //    1 / (1/m + r^2 / I_min).
  r_body_.assign(nb, {});
  for (int b = 0; b < nb; ++b) {
    const rigid::RigidBody& rb = bodies_[b];
    const double i_min = rb.Ib.minCoeff();
    for (int32_t n : nodes_[b]) {
      const Vector3d Xn(X[3 * n], X[3 * n + 1], X[3 * n + 2]);
      r_body_[b].push_back(rigid::body_coordinates(rb, Xn));
      const double r2 = (Xn - rb.c0).squaredNorm();
      node_mass[n] = i_min > 0.0 ? 1.0 / (1.0 / rb.m + r2 / i_min) : rb.m;
    }
  }
  // *MAT_RIGID CMO = 1 constraints, from any part of the body (codes 1 x, 2 y, 3 z, 4 xy, 5 yz,
  // 6 zx, 7 xyz; CON1 translations, CON2 rotations).
  constrained_.assign(nb, {});
  auto code_axes = [](int code, bool axes[3]) {
    static const bool table[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                     {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}};
    for (int i = 0; i < 3; ++i) axes[i] = code >= 0 && code <= 7 && table[code][i];
  };
  for (int p = 0; p < np; ++p) {
    if (body_of_part[p] < 0) continue;
    const MatRigid& mr = std::get<MatRigid>(model.materials[model.parts[p].material].data);
    if (mr.cmo != 1.0) continue;
    bool t[3], r[3];
    code_axes(mr.con1, t);
    code_axes(mr.con2, r);
    for (int i = 0; i < 3; ++i) {
      constrained_[body_of_part[p]][i] = constrained_[body_of_part[p]][i] || t[i];
      constrained_[body_of_part[p]][3 + i] = constrained_[body_of_part[p]][3 + i] || r[i];
    }
  }
  accel_.assign(nb, Vector3d::Zero());
  alpha_.assign(nb, Vector3d::Zero());
  reaction_f_.assign(nb, Vector3d::Zero());
  reaction_m_.assign(nb, Vector3d::Zero());
  base_.assign(model.prescribed_rigid.size(), std::numeric_limits<double>::quiet_NaN());
}

bool RigidSet::free_body(int b) const {
  for (bool c : constrained_[b])
    if (c) return false;
  const rigid::RigidBody& rb = bodies_[b];
  return prescribed_[b].empty() && rb.m > 0.0 && rb.Ib.minCoeff() > 0.0;
}

double RigidSet::step(const Model& model, const double* f, const double g[3], double t, double dt,
                      double dt_avg, double* x, double* v, const std::vector<Vector3d>* moments,
                      const ImplicitDamping* damping) {
  double work = 0.0;
  const Vector3d gvec(g[0], g[1], g[2]);
  const int nb = size();
  std::vector<Vector3d> F(nb), M(nb), dv(nb, Vector3d::Zero()), dw(nb, Vector3d::Zero());
  std::vector<rigid::Prescription> presc(nb);
  std::vector<uint8_t> driven(nb, 0);
  for (int b = 0; b < nb; ++b) {
    const rigid::RigidBody& rb = bodies_[b];
    const rigid::RigidState& s = states_[b];
    F[b] = -rb.m * gvec;
    M[b] = Vector3d::Zero();
    for (int32_t n : nodes_[b]) {
      const Vector3d fn(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
      const Vector3d r = Vector3d(x[3 * n], x[3 * n + 1], x[3 * n + 2]) - s.x;
      F[b] += fn;
      M[b] += r.cross(fn);
    }
    if (moments) M[b] += (*moments)[b];
    // *MAT_RIGID CMO = 1: translations (CON1) and rotations (CON2) held in global directions.
    for (int k = 0; k < 6; ++k)
      if (constrained_[b][k]) {
        presc[b][k] = {rigid::Vad::Velocity, 0.0};
        driven[b] = 1;
      }
    for (int i : prescribed_[b]) {
      const PrescribedMotionRigid& pm = model.prescribed_rigid[i];
      if (t < pm.birth || t > pm.death) continue;
      const int k = rigid::dof_index(pm.dof);
      const Curve& c = model.curves[pm.curve];
      driven[b] = 1;
      if (pm.vad == 0) {
        presc[b][k] = {rigid::Vad::Velocity, pm.sf * c.eval(t + 0.5 * dt)};
      } else if (pm.vad == 1) {
        presc[b][k] = {rigid::Vad::Acceleration, pm.sf * c.eval(t)};
      } else {
        // Displacement relative to the state at BIRTH, as for nodes (no jump at activation).
        if (std::isnan(base_[i])) base_[i] = k < 3 ? states_[b].x[k] - rb.c0[k] : states_[b].theta[k - 3];
        presc[b][k] = {rigid::Vad::Displacement, base_[i] + pm.sf * (c.eval(t + dt) - c.eval(pm.birth))};
      }
    }
  }

  auto advance = [&](int b, const Vector3d& Fb, const Vector3d& Mb) {
    const rigid::RigidBody& rb = bodies_[b];
    rigid::RigidState& s = states_[b];
    const Vector3d v_old = s.v, w_old = s.w;
    const rigid::StepResult res = rigid::step(rb, s, Fb, Mb, dt, dt_avg, driven[b] ? &presc[b] : nullptr);
    const Vector3d f_ext = -rb.m * gvec + res.F_reaction;
    work += dt_avg * (f_ext.dot(0.5 * (v_old + s.v)) + res.M_reaction.dot(0.5 * (w_old + s.w)));
    reaction_f_[b] = res.F_reaction;
    reaction_m_[b] = res.M_reaction;
    dv[b] = s.v - v_old;
    dw[b] = s.w - w_old;
    accel_[b] = dt_avg > 0.0 ? Vector3d(dv[b] / dt_avg) : Vector3d::Zero();
    alpha_[b] = dt_avg > 0.0 ? Vector3d(dw[b] / dt_avg) : Vector3d::Zero();
    place_body(b, x, v);
  };

  // Semi-implicit damping (docs/theory.md, "Damping on rigid bodies"): the free bodies K solve
  // (M_KK + dt_avg C_KK) dV_K = dt_avg (F_K - C_Kj dV_j) with j the driven bodies (stepped first)
  // and the deformable nodes at the elements' other ends (dv = v^n+1/2 - v^n-1/2, already
  // known); each free body is then given F - (C dV)_K, the damping force at the end of the step.
  std::vector<int> K;
  if (damping && dt_avg > 0.0)
    for (int b = 0; b < nb; ++b)
      if (!driven[b] && free_body(b)) K.push_back(b);
  if (K.empty()) {
    for (int b = 0; b < nb; ++b) advance(b, F[b], M[b]);
    return work;
  }
  for (int b = 0; b < nb; ++b)
    if (driven[b] || !free_body(b)) advance(b, F[b], M[b]);
  const std::vector<double>& C = *damping->bodies;
  const size_t ld = static_cast<size_t>(6) * nb;
  auto Cbb = [&](int bi, int p, int bj, int q) { return C[(6 * bi + p) * ld + 6 * bj + q]; };
  const int nk = static_cast<int>(K.size());
  std::vector<int> slot(nb, -1);
  for (int i = 0; i < nk; ++i) slot[K[i]] = i;
  // C_Kj dV_j of the driven bodies and the deformable nodes
  Eigen::VectorXd known = Eigen::VectorXd::Zero(6 * nk);
  for (int i = 0; i < nk; ++i)
    for (int bj = 0; bj < nb; ++bj) {
      if (slot[bj] >= 0) continue;
      double V[6] = {dv[bj][0], dv[bj][1], dv[bj][2], dw[bj][0], dw[bj][1], dw[bj][2]};
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) known[6 * i + p] += Cbb(K[i], p, bj, q) * V[q];
    }
  for (const DampingLink& k : *damping->links)
    for (int end = 0; end < 2; ++end) {  // a body end of K, the other end on a node
      const int i = k.body[end] >= 0 ? slot[k.body[end]] : -1;
      const int other = 1 - end;
      if (i < 0 || k.body[other] >= 0) continue;
      const double* vn = &v[3 * k.node[other]];
      const double* vp = &damping->v_prev[3 * k.node[other]];
      double rate = 0.0;
      for (int q = 0; q < 3; ++q) rate += k.g[other][q] * (vn[q] - vp[q]);
      for (int p = 0; p < 6; ++p) known[6 * i + p] += k.c * k.g[end][p] * rate;
    }
  Eigen::MatrixXd CKK(6 * nk, 6 * nk);
  for (int i = 0; i < nk; ++i)
    for (int j = 0; j < nk; ++j)
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) CKK(6 * i + p, 6 * j + q) = Cbb(K[i], p, K[j], q);
  Eigen::MatrixXd A = dt_avg * CKK;
  Eigen::VectorXd rhs(6 * nk);
  for (int i = 0; i < nk; ++i) {
    const rigid::RigidBody& rb = bodies_[K[i]];
    for (int k = 0; k < 3; ++k) A(6 * i + k, 6 * i + k) += rb.m;
    A.block<3, 3>(6 * i + 3, 6 * i + 3) += rigid::inertia_global(rb, states_[K[i]].R);
    rhs.segment<3>(6 * i) = dt_avg * F[K[i]];
    rhs.segment<3>(6 * i + 3) = dt_avg * M[K[i]];
  }
  rhs -= dt_avg * known;
  const Eigen::VectorXd dV = A.ldlt().solve(rhs);
  const Eigen::VectorXd corr = -(CKK * dV + known);
  for (int i = 0; i < nk; ++i) {
    const Vector3d Fc = corr.segment<3>(6 * i), Mc = corr.segment<3>(6 * i + 3);
    advance(K[i], F[K[i]] + Fc, M[K[i]] + Mc);
  }
  return work;
}

void RigidSet::place_body(int b, double* x, double* v) const {
  for (size_t k = 0; k < nodes_[b].size(); ++k) {
    const int32_t n = nodes_[b][k];
    const Vector3d xn = rigid::node_position(states_[b], r_body_[b][k]);
    const Vector3d vn = rigid::node_velocity(states_[b], r_body_[b][k]);
    for (int d = 0; d < 3; ++d) {
      x[3 * n + d] = xn[d];
      v[3 * n + d] = vn[d];
    }
  }
}

void RigidSet::place(double* x, double* v) const {
  for (int b = 0; b < size(); ++b) place_body(b, x, v);
}

void RigidSet::end_of_step(const Model& model, const double* f, const double* x, const double g[3], double t,
                           double dt, double& kinetic, double& half_work,
                           const std::vector<Vector3d>* moments) const {
  kinetic = 0.0;
  half_work = 0.0;
  const Vector3d gvec(g[0], g[1], g[2]);
  for (int b = 0; b < size(); ++b) {
    const rigid::RigidBody& rb = bodies_[b];
    const rigid::RigidState& s = states_[b];
    Vector3d F = -rb.m * gvec, M = Vector3d::Zero();
    for (int32_t n : nodes_[b]) {
      const Vector3d fn(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
      F += fn;
      M += (Vector3d(x[3 * n], x[3 * n + 1], x[3 * n + 2]) - s.x).cross(fn);
    }
    if (moments) M += (*moments)[b];
    std::array<bool, 6> held = constrained_[b];
    for (int i : prescribed_[b]) {
      const PrescribedMotionRigid& pm = model.prescribed_rigid[i];
      if (t >= pm.birth && t <= pm.death) held[rigid::dof_index(pm.dof)] = true;
    }
    Vector3d v = s.v;
    for (int k = 0; k < 3; ++k) {
      // External action: the body load, plus on a held dof the reaction that cancels the total.
      const double action = held[k] ? -rb.m * g[k] - F[k] : -rb.m * g[k];
      half_work += action * 0.5 * dt * s.v[k];
      if (!held[k]) v[k] += 0.5 * dt * F[k] / rb.m;
    }
    kinetic += 0.5 * rb.m * v.squaredNorm();
    const bool any_rot_held = held[3] || held[4] || held[5];
    if (any_rot_held) {
      for (int k = 0; k < 3; ++k)
        if (held[3 + k]) half_work += -M[k] * 0.5 * dt * s.w[k];
      kinetic += 0.5 * s.w.dot(rigid::inertia_global(rb, s.R) * s.w);
    } else {
      const Vector3d L = s.L + 0.5 * dt * M;
      kinetic += 0.5 * L.dot(rigid::inertia_global_inv(rb, s.R) * L);
    }
  }
}

double RigidSet::kinetic_energy() const {
  double e = 0.0;
  for (int b = 0; b < size(); ++b)
    e += rigid::translational_energy(bodies_[b], states_[b]) + rigid::rotational_energy(bodies_[b], states_[b]);
  return e;
}

void RigidSet::scale_velocities(double factor, double* x, double* v) {
  for (rigid::RigidState& st : states_) {
    st.v *= factor;
    st.L *= factor;
    st.w *= factor;
  }
  if (factor == 0.0) std::fill(base_.begin(), base_.end(), std::numeric_limits<double>::quiet_NaN());
  place(x, v);
}

std::array<bool, 6> RigidSet::held_dofs(int b) const {
  std::array<bool, 6> held = constrained_[b];
  if (!prescribed_[b].empty()) held.fill(true);  // a driven body: every dof follows its motion
  return held;
}

void RigidSet::wrench(int b, const double* f, const double* x, const double g[3],
                      const std::vector<Vector3d>* moments, Vector3d& F, Vector3d& M) const {
  const rigid::RigidBody& rb = bodies_[b];
  const rigid::RigidState& s = states_[b];
  F = -rb.m * Vector3d(g[0], g[1], g[2]);
  M = Vector3d::Zero();
  for (int32_t n : nodes_[b]) {
    const Vector3d fn(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
    F += fn;
    M += (Vector3d(x[3 * n], x[3 * n + 1], x[3 * n + 2]) - s.x).cross(fn);
  }
  if (moments) M += (*moments)[b];
}

void RigidSet::set_pose(int b, const Vector3d& centre, const Eigen::Matrix3d& R, double* x, double* v) {
  rigid::RigidState& s = states_[b];
  s.x = centre;
  s.R = R;
  s.v.setZero();
  s.L.setZero();
  s.w.setZero();
  place_body(b, x, v);
}

}  // namespace neckdyn
