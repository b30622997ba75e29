// The Simulation's state as a static problem (include/neckdyn/solver/static_problem.hpp): the
// unknowns, their coupling, and the residual from the Simulation's own force stages.
#include "neckdyn/solver/static_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "simulation_impl.hpp"

namespace neckdyn {

namespace {

// The history step of a static force pass: long enough that every Prony term has relaxed
// (exp(-beta dt) = 0 and the ramp (1 - exp(-beta dt)) / (beta dt) = 0 to double precision), so
// the viscous stress is zero and the stress is the long-term (hyperelastic) one.
constexpr double kRelaxedStep = 1e300;

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, theta / a).toRotationMatrix();
}

}  // namespace

struct StaticProblem::Impl {
  Simulation::Impl& s;
  // Unknown j: node (or body) and component.
  std::vector<int32_t> node_of;  // node index, -1 for a body dof
  std::vector<int> body_of;      // body index, -1 for a node dof
  std::vector<int> comp;         // 0-2 (node), 0-5 (body)
  std::vector<std::vector<int>> owner_dofs;
  std::vector<std::vector<int>> neighbours;
  std::vector<double> x_base;                 // node positions of the base configuration
  std::vector<Eigen::Vector3d> c_base;        // body centres
  std::vector<Eigen::Matrix3d> R_base;        // body rotations
  std::vector<SolidBatch> saved_batches;      // element history at construction
  double length = 1.0;

  explicit Impl(Simulation::Impl& sim) : s(sim) {}

  void apply(const Eigen::VectorXd& u, double t) {
    s.x = x_base;
    std::fill(s.v_half.begin(), s.v_half.end(), 0.0);
    const int nb = s.rigids ? s.rigids->size() : 0;
    std::vector<Eigen::Vector3d> dc(nb, Eigen::Vector3d::Zero()), dth(nb, Eigen::Vector3d::Zero());
    for (int j = 0; j < static_cast<int>(u.size()); ++j) {
      if (node_of[j] >= 0) s.x[3 * node_of[j] + comp[j]] += u[j];
      else if (comp[j] < 3) dc[body_of[j]][comp[j]] = u[j];
      else dth[body_of[j]][comp[j] - 3] = u[j];
    }
    for (int b = 0; b < nb; ++b)
      s.rigids->set_pose(b, c_base[b] + dc[b], rotation_of(dth[b]) * R_base[b], s.x.data(), s.v_half.data());
    s.clock.t = t;
    s.v_now_cycle = -1;
    s.peaks_cycle = -1;
  }

  void force_pass() {
    const double save = s.clock.dt_half_prev;
    s.clock.dt_half_prev = kRelaxedStep;
    try {
      s.compute_forces();
      s.assemble();
      s.add_assembled_forces();
    } catch (...) {
      s.clock.dt_half_prev = save;
      throw;
    }
    s.clock.dt_half_prev = save;
  }

  void gather(Eigen::VectorXd& r) const {
    const int n = static_cast<int>(node_of.size());
    r.resize(n);
    const int nb = s.rigids ? s.rigids->size() : 0;
    std::vector<Eigen::Vector3d> F(nb), M(nb);
    double g[3] = {0.0, 0.0, 0.0};
    if (nb > 0) s.body_loads->acceleration(s.clock.t, g);
    for (int b = 0; b < nb; ++b)
      s.rigids->wrench(b, s.force.data(), s.x.data(), g, s.joints ? &s.joint_moments : nullptr, F[b], M[b]);
    for (int j = 0; j < n; ++j) {
      if (node_of[j] >= 0) r[j] = s.force[3 * node_of[j] + comp[j]];
      else r[j] = comp[j] < 3 ? F[body_of[j]][comp[j]] : M[body_of[j]][comp[j] - 3];
    }
  }
};

StaticProblem::StaticProblem(Simulation& sim) : impl_(std::make_unique<Impl>(*sim.impl_)) {
  Impl& p = *impl_;
  Simulation::Impl& s = p.s;
  const int nn = s.nn;
  const int nb = s.rigids ? s.rigids->size() : 0;
  // Owners: nodes first (node order), then bodies.
  std::vector<int> owner_of_node(nn, -1), owner_of_body(nb, -1);
  for (int i = 0; i < nn; ++i) {
    if (s.dof_kind[3 * i] == kRigid) continue;
    std::vector<int> dofs;
    for (int d = 0; d < 3; ++d)
      if (s.dof_kind[3 * i + d] == kFree && s.mass[i] > 0.0) {
        dofs.push_back(static_cast<int>(p.node_of.size()));
        p.node_of.push_back(i);
        p.body_of.push_back(-1);
        p.comp.push_back(d);
      }
    if (dofs.empty()) continue;
    owner_of_node[i] = static_cast<int>(p.owner_dofs.size());
    p.owner_dofs.push_back(std::move(dofs));
  }
  for (int b = 0; b < nb; ++b) {
    const std::array<bool, 6> held = s.rigids->held_dofs(b);
    std::vector<int> dofs;
    for (int d = 0; d < 6; ++d)
      if (!held[d]) {
        dofs.push_back(static_cast<int>(p.node_of.size()));
        p.node_of.push_back(-1);
        p.body_of.push_back(b);
        p.comp.push_back(d);
      }
    if (dofs.empty()) continue;
    owner_of_body[b] = static_cast<int>(p.owner_dofs.size());
    p.owner_dofs.push_back(std::move(dofs));
  }
  auto owner = [&](int32_t node) {
    const int b = s.rigids ? s.rigids->body_of(node) : -1;
    return b >= 0 ? owner_of_body[b] : owner_of_node[node];
  };
  // Coupling: the owners of each element's nodes.
  std::vector<std::set<int>> nb_sets(p.owner_dofs.size());
  auto couple = [&](const int32_t* nodes, int count) {
    int own[8];
    int k = 0;
    for (int a = 0; a < count; ++a)
      if (nodes[a] >= 0) {
        const int o = owner(nodes[a]);
        if (o >= 0) own[k++] = o;
      }
    for (int a = 0; a < k; ++a)
      for (int c = 0; c < k; ++c) nb_sets[own[a]].insert(own[c]);
  };
  for (const SolidElement& e : s.model.solids) couple(e.nodes.data(), 8);
  for (const DiscreteElement& e : s.model.discretes) {
    const int32_t n[2] = {e.n1, e.n2};
    couple(n, 2);
  }
  for (const BeamElement& e : s.model.beams) {
    const int32_t n[2] = {e.n1, e.n2};
    couple(n, 2);
  }
  p.neighbours.resize(p.owner_dofs.size());
  for (size_t o = 0; o < nb_sets.size(); ++o) {
    nb_sets[o].insert(static_cast<int>(o));
    p.neighbours[o].assign(nb_sets[o].begin(), nb_sets[o].end());
  }
  p.x_base = s.x;
  for (int b = 0; b < nb; ++b) {
    p.c_base.push_back(s.rigids->state(b).x);
    p.R_base.push_back(s.rigids->state(b).R);
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = 0; i < nn; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.x[3 * i + d]);
      hi[d] = std::max(hi[d], s.x[3 * i + d]);
    }
  p.length = nn > 0 && (hi - lo).norm() > 0.0 ? (hi - lo).norm() : 1.0;
  p.saved_batches = s.batches;
}

StaticProblem::~StaticProblem() = default;

int StaticProblem::size() const { return static_cast<int>(impl_->node_of.size()); }
int StaticProblem::owner_count() const { return static_cast<int>(impl_->owner_dofs.size()); }
const std::vector<int>& StaticProblem::owner_dofs(int o) const { return impl_->owner_dofs[o]; }
const std::vector<int>& StaticProblem::owner_neighbours(int o) const { return impl_->neighbours[o]; }
bool StaticProblem::owner_is_body(int o) const { return impl_->node_of[impl_->owner_dofs[o][0]] < 0; }
bool StaticProblem::is_rotation(int j) const { return impl_->node_of[j] < 0 && impl_->comp[j] >= 3; }
double StaticProblem::length_scale() const { return impl_->length; }

std::string StaticProblem::dof_name(int j) const {
  const Impl& p = *impl_;
  static const char* axis[3] = {"x", "y", "z"};
  if (p.node_of[j] >= 0) return fmt::format("node {} {}", p.s.model.node_ids[p.node_of[j]], axis[p.comp[j]]);
  const int b = p.body_of[j];
  return fmt::format("rigid body {} ({}) {} {}", p.s.rigids->id(b), p.s.rigids->name(b),
                     p.comp[j] < 3 ? "translation" : "rotation", axis[p.comp[j] % 3]);
}

void StaticProblem::residual(const Eigen::VectorXd& u, double t, Eigen::VectorXd& r) {
  impl_->apply(u, t);
  impl_->force_pass();
  impl_->gather(r);
}

double StaticProblem::load_norm(double t) {
  const Impl& p = *impl_;
  double g[3] = {0.0, 0.0, 0.0};
  p.s.body_loads->acceleration(t, g);
  double sum = 0.0;
  for (size_t j = 0; j < p.node_of.size(); ++j) {
    double f = 0.0;
    if (p.node_of[j] >= 0) f = p.s.mass_phys[p.node_of[j]] * g[p.comp[j]];
    else if (p.comp[j] < 3) f = p.s.rigids->body(p.body_of[j]).m * g[p.comp[j]];
    sum += f * f;
  }
  return std::sqrt(sum);
}

void StaticProblem::rebase(const Eigen::VectorXd& u) {
  Impl& p = *impl_;
  p.apply(u, p.s.clock.t);
  p.x_base = p.s.x;
  for (size_t b = 0; b < p.c_base.size(); ++b) {
    p.c_base[b] = p.s.rigids->state(static_cast<int>(b)).x;
    p.R_base[b] = p.s.rigids->state(static_cast<int>(b)).R;
  }
}

void StaticProblem::commit(double t) {
  Impl& p = *impl_;
  p.apply(Eigen::VectorXd::Zero(size()), t);
  p.s.batches = p.saved_batches;  // same sizes: the arrays keep their storage (the gather table)
  p.force_pass();
}

}  // namespace neckdyn
