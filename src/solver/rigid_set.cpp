#include "rigid_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/errors.hpp"
#include "neckdyn/model/rigid_groups.hpp"

namespace neckdyn {

using Eigen::Vector3d;

namespace {

std::string where(const SourceLoc& loc) { return fmt::format("{}:{}", loc.file, loc.line); }

}  // namespace

// What the set-up steps hand on: per part, its *PART_INERTIA and whether it keeps out of the
// mass of its body; per body, the card that defines it and its mass points.
struct RigidSet::Build {
  const Model& model;
  const RigidGroups groups;
  const std::vector<double>& X;
  std::vector<std::string> card;              // [body] where it is defined, for messages
  std::vector<int> inertia_of_part;           // [part] index into Model::part_inertias, -1
  std::vector<char> keeps_lead;               // [part] merged with IFLAG = 1
  std::vector<std::vector<Vector3d>> pts;     // [body] mass points
  std::vector<std::vector<double>> pms;       // [body] their masses
  Build(const Model& m, const std::vector<double>& x) : model(m), groups(m), X(x) {}
  Vector3d point(int32_t n) const { return Vector3d(X[3 * n], X[3 * n + 1], X[3 * n + 2]); }
};

RigidSet::RigidSet(const Model& model, const std::vector<double>& X, std::vector<double>& node_mass) {
  NECKDYN_ASSERT(X.size() == 3 * model.node_x.size() && node_mass.size() == model.node_x.size(),
                 "RigidSet: X and node_mass must have 3 and 1 entries per node");
  node_body_.assign(model.node_x.size(), -1);
  Build b(model, X);
  name_bodies(b);
  if (ids_.empty()) return;
  collect_element_points(b);
  collect_shell_points(b);
  collect_node_points(b, node_mass);
  make_bodies(b);
  set_initial_states(b);
  to_body_coordinates(X, node_mass);
  collect_constraints(b);
  const size_t nb = bodies_.size();
  accel_.assign(nb, Vector3d::Zero());
  alpha_.assign(nb, Vector3d::Zero());
  reaction_f_.assign(nb, Vector3d::Zero());
  reaction_m_.assign(nb, Vector3d::Zero());
  base_.assign(model.prescribed_rigid.size(), std::numeric_limits<double>::quiet_NaN());
}

// The bodies (RigidGroups order): ids, names, first parts, defining cards.
void RigidSet::name_bodies(Build& b) {
  const Model& model = b.model;
  for (int body = 0; body < b.groups.part_bodies(); ++body) {
    const int root = b.groups.lead_part(body);
    ids_.push_back(model.parts[root].id);
    names_.push_back(model.parts[root].heading);
    parts_.push_back(root);
    b.card.push_back(fmt::format("{}: *PART {}", where(model.parts[root].loc), model.parts[root].id));
  }
  for (const NodalRigidBody& nrb : model.nodal_rigid_bodies) {
    ids_.push_back(nrb.id);
    names_.push_back(fmt::format("nodal rigid body {}", nrb.id));
    parts_.push_back(-1);
    b.card.push_back(fmt::format("{}: *CONSTRAINED_NODAL_RIGID_BODY {}", where(nrb.loc), nrb.id));
  }
  nodes_.assign(ids_.size(), {});
}

// Node `node` belongs to body `body` (the card at `loc` puts it there); a node of two bodies is
// an error.
void RigidSet::claim(const Model& model, int32_t node, int body, const SourceLoc& loc) {
  if (node_body_[node] >= 0 && node_body_[node] != body)
    throw SetupError(fmt::format("{}: node {} belongs to rigid body {} and to rigid body {}", where(loc),
                                 model.node_ids[node], ids_[node_body_[node]], ids_[body]));
  if (node_body_[node] < 0) {
    node_body_[node] = body;
    nodes_[body].push_back(node);
  }
}

// The nodes of the rigid parts' solids join their bodies; the elements' lumped masses are mass
// points of the body, unless *PART_INERTIA gives the part's properties or the part is merged
// with IFLAG = 1 (the merged body keeps the lead's mass properties, so the constrained part
// contributes neither its elements' masses nor its *PART_INERTIA).
void RigidSet::collect_element_points(Build& b) {
  const Model& model = b.model;
  const int np = static_cast<int>(model.parts.size());
  b.pts.assign(ids_.size(), {});
  b.pms.assign(ids_.size(), {});
  b.keeps_lead.assign(np, 0);
  for (const RigidMerge& mg : model.rigid_merges)
    if (mg.iflag == 1) b.keeps_lead[mg.constrained] = 1;
  b.inertia_of_part.assign(np, -1);
  for (size_t i = 0; i < model.part_inertias.size(); ++i)
    b.inertia_of_part[model.part_inertias[i].part] = static_cast<int>(i);

  std::vector<std::vector<int32_t>> solid_of_part(np);  // Model::solids index of each entry
  for (size_t s = 0; s < model.solids.size(); ++s) {
    const SolidElement& el = model.solids[s];
    const int body = b.groups.body_of_part(el.part);
    if (body < 0) continue;
    const int npe = el.shape == SolidShape::Hex8 ? 8 : 6;
    for (int k = 0; k < npe; ++k) claim(model, el.nodes[k], body, el.loc);
    solid_of_part[el.part].push_back(static_cast<int32_t>(s));
  }
  for (int p = 0; p < np; ++p) {
    const int body = b.groups.body_of_part(p);
    if (body < 0 || b.inertia_of_part[p] >= 0 || solid_of_part[p].empty() || b.keeps_lead[p]) continue;
    const MatRigid& mr = std::get<MatRigid>(model.materials[model.parts[p].material].data);
    const MatElastic as_elastic{mr.rho, mr.E, mr.pr};
    // One batch per shape, only for its volumes and lumped masses.
    for (SolidShape shape : {SolidShape::Hex8, SolidShape::Wedge6}) {
      SolidBatchInit init;
      init.form = shape == SolidShape::Hex8 ? SolidFormulation::Hex1Point : SolidFormulation::WedgeSelectiveReduced;
      init.mat = make_elastic_params(as_elastic);
      for (size_t e = 0; e < solid_of_part[p].size(); ++e)
        if (model.solids[solid_of_part[p][e]].shape == shape) {
          init.element.push_back(static_cast<int32_t>(e));
          init.conn.push_back(model.solids[solid_of_part[p][e]].nodes);
        }
      if (init.conn.empty()) continue;
      std::optional<SolidBatch> made;
      try {
        made.emplace(init, b.X.data());
      } catch (const InvalidElementError& e) {
        ElementFailure f = e.failure();
        f.solid = solid_of_part[p][init.element[f.element]];
        const SolidElement& el = model.solids[f.solid];
        throw SetupError(fmt::format("{}: *ELEMENT_SOLID {} (rigid part {}): negative or zero volume in the "
                                     "reference configuration (check the node order)",
                                     where(el.loc), el.id, model.parts[el.part].id),
                         f);
      }
      for (int e = 0; e < made->size(); ++e)
        for (int k = 0; k < made->nodes_per_element(); ++k) {
          b.pts[body].push_back(b.point(made->nodes(e)[k]));
          b.pms[body].push_back(made->node_mass(e));
        }
    }
  }
}

// Rigid shells: their nodes join their bodies; area x thickness x density, lumped equally on the
// nodes, are mass points (unless *PART_INERTIA gives the part's properties or the part keeps its
// lead's, as for solids).
void RigidSet::collect_shell_points(Build& b) {
  const Model& model = b.model;
  for (const ShellElement& el : model.shells) {
    const int body = b.groups.body_of_part(el.part);
    if (body < 0) continue;
    const int npe = el.triangle() ? 3 : 4;
    for (int k = 0; k < npe; ++k) claim(model, el.nodes[k], body, el.loc);
    if (b.inertia_of_part[el.part] >= 0 || b.keeps_lead[el.part]) continue;
    const double rho = std::get<MatRigid>(model.materials[model.parts[el.part].material].data).rho;
    const Vector3d x0 = b.point(el.nodes[0]), x1 = b.point(el.nodes[1]);
    const Vector3d x2 = b.point(el.nodes[2]), x3 = b.point(el.nodes[3]);
    const double area = 0.5 * (x2 - x0).cross(x3 - x1).norm();
    double t = 0.0;
    for (int k = 0; k < npe; ++k) t += el.thickness[k] / npe;
    if (!(area * t > 0.0))
      throw SetupError(fmt::format("{}: *ELEMENT_SHELL {} (rigid part {}): zero area or thickness", where(el.loc),
                                   el.id, model.parts[el.part].id));
    for (int k = 0; k < npe; ++k) {
      b.pts[body].push_back(b.point(el.nodes[k]));
      b.pms[body].push_back(rho * area * t / npe);
    }
  }
}

// *CONSTRAINED_EXTRA_NODES and the nodal rigid bodies' nodes join their bodies; the nodal masses
// of each body's nodes (deformable elements attached there and *ELEMENT_MASS) are mass points,
// except extra nodes with IFLAG = 0 on a body whose *PART_INERTIA already includes them
// (LS-DYNA semantics).
void RigidSet::collect_node_points(Build& b, const std::vector<double>& node_mass) {
  const Model& model = b.model;
  std::vector<char> skip_node_mass(model.node_x.size(), 0);
  for (const ExtraNodes& en : model.extra_nodes) {
    const int body = b.groups.body_of_part(en.part);
    for (int32_t n : en.nodes) {
      claim(model, n, body, en.loc);
      if (en.iflag == 0 && b.inertia_of_part[en.part] >= 0) skip_node_mass[n] = 1;
    }
  }
  for (size_t i = 0; i < model.nodal_rigid_bodies.size(); ++i)
    for (int32_t n : model.nodal_rigid_bodies[i].nodes)
      claim(model, n, b.groups.nodal_body(static_cast<int32_t>(i)), model.nodal_rigid_bodies[i].loc);

  for (size_t body = 0; body < nodes_.size(); ++body)
    for (int32_t n : nodes_[body]) {
      if (skip_node_mass[n] || node_mass[n] <= 0.0) continue;
      b.pts[body].push_back(b.point(n));
      b.pms[body].push_back(node_mass[n]);
    }
}

// Mass properties of each body: its mass points, merged with the *PART_INERTIA of its parts.
void RigidSet::make_bodies(Build& b) {
  const Model& model = b.model;
  const int np = static_cast<int>(model.parts.size());
  const int nb = static_cast<int>(ids_.size());
  bodies_.reserve(nb);
  for (int body = 0; body < nb; ++body) {
    bool have = false;
    std::string card = b.card[body];  // the *PART_INERTIA when it gives the properties
    rigid::RigidMass mp;
    if (!b.pts[body].empty()) {
      mp = rigid::mass_from_points(b.pts[body], b.pms[body]);
      have = mp.m > 0.0;
    }
    for (int p = 0; p < np; ++p) {
      if (b.groups.body_of_part(p) != body || b.inertia_of_part[p] < 0 || b.keeps_lead[p]) continue;
      const PartInertia& pi = model.part_inertias[b.inertia_of_part[p]];
      Vector3d c(pi.xc, pi.yc, pi.zc);
      if (pi.node >= 0) c = b.point(pi.node);
      const rigid::RigidMass given =
          rigid::mass_from_part_inertia(pi.tm, c, pi.ixx, pi.ixy, pi.ixz, pi.iyy, pi.iyz, pi.izz);
      mp = have ? rigid::merge(mp, given) : given;
      have = true;
      card = fmt::format("{}: *PART_INERTIA of part {}", where(pi.loc), model.parts[p].id);
    }
    if (!have)
      throw SetupError(fmt::format("{}: rigid body {} ({}) has no mass: give its part elements with density, a "
                                   "*PART_INERTIA, or nodes with mass",
                                   card, ids_[body], names_[body]));
    if (nodes_[body].size() < 3 && mp.I.trace() <= 0.0)
      throw SetupError(fmt::format("{}: rigid body {} ({}) has no rotational inertia (fewer than 3 nodes and "
                                   "no *PART_INERTIA)",
                                   card, ids_[body], names_[body]));
    const std::string problem = rigid::validate(mp);
    if (!problem.empty())
      throw SetupError(fmt::format("{}: rigid body {} ({}): {}", card, ids_[body], names_[body], problem));
    bodies_.push_back(rigid::make_body(mp));
  }
}

// The body with id `id`: a body's own id (its first part's, or a nodal rigid body's PID), else
// the body of the part with that id; -1 when none.
int RigidSet::body_by_id(const Build& b, int64_t id) const {
  for (int body = 0; body < size(); ++body)
    if (ids_[body] == id) return body;
  for (size_t p = 0; p < b.model.parts.size(); ++p)
    if (b.model.parts[p].id == id && b.groups.body_of_part(static_cast<int32_t>(p)) >= 0)
      return b.groups.body_of_part(static_cast<int32_t>(p));
  return -1;
}

// Initial velocities (*PART_INERTIA, then *INITIAL_VELOCITY_RIGID_BODY) and the bodies'
// prescribed motions.
void RigidSet::set_initial_states(Build& b) {
  const Model& model = b.model;
  const int nb = size();
  std::vector<Vector3d> v0(nb, Vector3d::Zero()), w0(nb, Vector3d::Zero());
  for (const PartInertia& pi : model.part_inertias) {
    const int body = b.groups.body_of_part(pi.part);
    NECKDYN_ASSERT(body >= 0, "a *PART_INERTIA of a part that is not rigid");
    v0[body] = Vector3d(pi.v[0], pi.v[1], pi.v[2]);
    w0[body] = Vector3d(pi.w[0], pi.w[1], pi.w[2]);
  }
  for (const InitialVelocityRigid& iv : model.initial_velocities_rigid) {
    const int body = body_by_id(b, iv.rigid_id);
    if (body < 0) throw SetupError(fmt::format("{}: {} is not a rigid body", where(iv.loc), iv.rigid_id));
    v0[body] = Vector3d(iv.v[0], iv.v[1], iv.v[2]);
    w0[body] = Vector3d(iv.w[0], iv.w[1], iv.w[2]);
  }
  for (int body = 0; body < nb; ++body) states_.push_back(rigid::initial_state(bodies_[body], v0[body], w0[body]));

  prescribed_.assign(nb, {});
  for (size_t i = 0; i < model.prescribed_rigid.size(); ++i) {
    const PrescribedMotionRigid& pm = model.prescribed_rigid[i];
    const int body = pm.part >= 0 ? b.groups.body_of_part(pm.part) : body_by_id(b, pm.rigid_id);
    if (body < 0) throw SetupError(fmt::format("{}: {} is not a rigid body", where(pm.loc), pm.rigid_id));
    prescribed_[body].push_back(static_cast<int>(i));
  }
}

// Nodes in body coordinates; their masses move into the bodies. For the time step of discrete
// elements a body node gets the body's effective translational mass there, 1 / (1/m + r^2 / I_min).
void RigidSet::to_body_coordinates(const std::vector<double>& X, std::vector<double>& node_mass) {
  r_body_.assign(bodies_.size(), {});
  for (size_t body = 0; body < bodies_.size(); ++body) {
    const rigid::RigidBody& rb = bodies_[body];
    const double i_min = rb.Ib.minCoeff();
    for (int32_t n : nodes_[body]) {
      const Vector3d Xn(X[3 * n], X[3 * n + 1], X[3 * n + 2]);
      r_body_[body].push_back(rigid::body_coordinates(rb, Xn));
      const double r2 = (Xn - rb.c0).squaredNorm();
      node_mass[n] = i_min > 0.0 ? 1.0 / (1.0 / rb.m + r2 / i_min) : rb.m;
    }
  }
}

// *MAT_RIGID CMO = 1 constraints, from any part of the body (codes 1 x, 2 y, 3 z, 4 xy, 5 yz,
// 6 zx, 7 xyz; CON1 translations, CON2 rotations).
void RigidSet::collect_constraints(const Build& b) {
  const Model& model = b.model;
  constrained_.assign(bodies_.size(), {});
  auto code_axes = [](int code, bool axes[3]) {
    static const bool table[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                     {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}};
    for (int i = 0; i < 3; ++i) axes[i] = code >= 0 && code <= 7 && table[code][i];
  };
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const int body = b.groups.body_of_part(static_cast<int32_t>(p));
    if (body < 0) continue;
    const MatRigid& mr = std::get<MatRigid>(model.materials[model.parts[p].material].data);
    if (mr.cmo != 1.0) continue;
    bool t[3], r[3];
    code_axes(mr.con1, t);
    code_axes(mr.con2, r);
    for (int i = 0; i < 3; ++i) {
      constrained_[body][i] = constrained_[body][i] || t[i];
      constrained_[body][3 + i] = constrained_[body][3 + i] || r[i];
    }
  }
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
