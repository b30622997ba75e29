// Setting a Simulation up: the Model becomes flat node arrays, element batches, the discrete,
// rigid-body and joint sets, and the force providers; Impl::build() is the list of the steps.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "force_providers.hpp"
#include "simulation_impl.hpp"

namespace neckdyn {

namespace {

SolidFormulation formulation_of(const SectionSolid& sec, SolidShape shape) {
  if (shape == SolidShape::Wedge6) return SolidFormulation::WedgeSelectiveReduced;
  return sec.elform == 2 ? SolidFormulation::HexSelectiveReduced : SolidFormulation::Hex1Point;
}

SolidMaterial kernel_params(const Material& m) {
  if (std::optional<SolidMaterial> s = solid_material_of(m.data)) return *s;
  throw SetupError(fmt::format("{}:{}: material {} ({}) cannot be used for solid elements", m.loc.file,
                               m.loc.line, m.id, m.keyword));
}

// Groups the deformable solids into batches by (part, formulation): a part has one material and
// section. Rigid-body solids are left out.
std::vector<SolidBatchInit> group_solids(const Model& model) {
  std::map<std::pair<int, int>, int> batch_of;  // (part, formulation) -> init index
  std::vector<SolidBatchInit> inits;
  for (size_t s = 0; s < model.solids.size(); ++s) {
    const SolidElement& el = model.solids[s];
    const Part& part = model.parts[el.part];
    if (std::holds_alternative<MatRigid>(model.materials[part.material].data)) continue;  // rigid body
    const SolidFormulation form = formulation_of(model.sections[part.section], el.shape);
    auto key = std::make_pair(el.part, static_cast<int>(form));
    auto it = batch_of.find(key);
    if (it == batch_of.end()) {
      SolidBatchInit init;
      init.form = form;
      init.mat = kernel_params(model.materials[part.material]);
      const Hourglass& hg =
          part.hourglass >= 0 ? model.hourglasses[part.hourglass] : model.hourglass_default;
      init.hg.ihq = hg.ihq == 0 ? 1 : hg.ihq;
      init.hg.qm = hg.qm;
      init.bv.q1 = model.bulk_viscosity.q1;
      init.bv.q2 = model.bulk_viscosity.q2;
      if (part.hourglass >= 0) {
        init.bv.q1 = hg.q1;
        init.bv.q2 = hg.q2;
      }
      it = batch_of.emplace(key, static_cast<int>(inits.size())).first;
      inits.push_back(std::move(init));
    }
    SolidBatchInit& init = inits[it->second];
    init.element.push_back(static_cast<int32_t>(s));
    init.conn.push_back(el.nodes);
  }
  return inits;
}

}  // namespace

void Simulation::Impl::build() {
  if (!model.contacts.empty()) build_contacts();
  init_node_state();
  build_solid_batches();
  if (!model.discretes.empty()) discretes = std::make_unique<DiscreteSet>(model, X);
  lump_masses();
  build_rigid_bodies();
  classify_dofs();
  set_initial_velocities();
  build_joints();
  check_discrete_nodes();
  check_deflection_limits();
  ground_massless_nodes();
  if (model.timestep.dt2ms < 0.0) dt_target_ms = model.timestep.tssfac * std::fabs(model.timestep.dt2ms);
  apply_mass_scaling();
  build_force_providers();
  build_gather_table();
}

void Simulation::Impl::init_node_state() {
  nn = static_cast<int>(model.node_x.size());
  X.resize(3 * nn);
  for (int i = 0; i < nn; ++i)
    for (int d = 0; d < 3; ++d) X[3 * i + d] = model.node_x[i][d];
  x = X;
  v_half.assign(3 * nn, 0.0);
  v_now.assign(3 * nn, 0.0);
  a.assign(3 * nn, 0.0);
  mass.assign(nn, 0.0);
  force.assign(3 * nn, 0.0);
  v_prev.assign(3 * nn, 0.0);
  dof_kind.assign(3 * nn, kFree);
  pm_base.assign(model.prescribed.size(), std::numeric_limits<double>::quiet_NaN());
}

void Simulation::Impl::build_solid_batches() {
  std::vector<SolidBatchInit> inits = group_solids(model);
  solid_loc.assign(model.solids.size(), {-1, -1});
  batches.reserve(inits.size());  // (the force providers point at the batches)
  for (size_t b = 0; b < inits.size(); ++b) {
    try {
      batches.emplace_back(inits[b], X.data());
    } catch (const InvalidElementError& e) {
      ElementFailure f = e.failure();
      f.batch = static_cast<int32_t>(b);
      f.solid = inits[b].element[f.element];
      const SolidElement& el = model.solids[f.solid];
      throw SetupError(fmt::format("{}:{}: *ELEMENT_SOLID {} (part {}): negative or zero volume in "
                                   "the reference configuration (check the node order)",
                                   el.loc.file, el.loc.line, el.id, model.parts[el.part].id),
                       f);
    }
    for (int e = 0; e < batches[b].size(); ++e)
      solid_loc[batches[b].model_element(e)] = {static_cast<int32_t>(b), e};
    solid_count += batches[b].size();
  }
}

// The contact interfaces, before the node arrays: with IGNORE = 0 their initially penetrating
// slave nodes are moved back onto the surface in the reference state.
void Simulation::Impl::build_contacts() {
  std::vector<double> X0(3 * model.node_x.size());
  for (size_t i = 0; i < model.node_x.size(); ++i)
    for (int d = 0; d < 3; ++d) X0[3 * i + d] = model.node_x[i][d];
  contacts = std::make_unique<ContactSet>(model, X0, std::vector<uint8_t>{});
  for (size_t i = 0; i < model.node_x.size(); ++i)
    for (int d = 0; d < 3; ++d) model.node_x[i][d] = X0[3 * i + d];
}

// Lumped masses: the solids' (batch order), then the point masses.
void Simulation::Impl::lump_masses() {
  for (const SolidBatch& B : batches)
    for (int e = 0; e < B.size(); ++e)
      for (int k = 0; k < B.nodes_per_element(); ++k) mass[B.nodes(e)[k]] += B.node_mass(e);
  for (const PointMass& pm : model.point_masses) mass[pm.node] += pm.mass;
  for (const ShellElement& sh : model.shells) {  // *MAT_NULL skins: area x thickness x density
    const auto* null = std::get_if<MatNull>(&model.materials[model.parts[sh.part].material].data);
    if (!null) continue;
    const int npe = sh.triangle() ? 3 : 4;
    const auto& a = model.node_x[sh.nodes[0]];
    const auto& b = model.node_x[sh.nodes[1]];
    const auto& c = model.node_x[sh.nodes[2]];
    const auto& d = model.node_x[sh.nodes[3]];
    const double p[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]}, q[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
    const double area = 0.5 * std::sqrt(std::pow(p[1] * q[2] - p[2] * q[1], 2) + std::pow(p[2] * q[0] - p[0] * q[2], 2) +
                                        std::pow(p[0] * q[1] - p[1] * q[0], 2));
    double t = 0.0;
    for (int k = 0; k < npe; ++k) t += sh.thickness[k] / npe;
    for (int k = 0; k < npe; ++k) mass[sh.nodes[k]] += null->rho * area * t / npe;
  }
  mass_phys = mass;
  phys_mass_total = 0.0;
  for (double m : mass_phys) phys_mass_total += m;
}

// Rigid bodies take their nodes' masses (and the masses of their own elements); body loads on
// them act at their centres of mass.
void Simulation::Impl::build_rigid_bodies() {
  if (model.nodal_rigid_bodies.empty() &&
      std::none_of(model.parts.begin(), model.parts.end(), [&](const Part& p) {
        return std::holds_alternative<MatRigid>(model.materials[p.material].data);
      }))
    return;
  const double before = phys_mass_total;
  rigids = std::make_unique<RigidSet>(model, X, mass);
  double moved = 0.0;
  for (int i = 0; i < nn; ++i)
    if (rigids->body_of(i) >= 0) {
      moved += mass_phys[i];
      mass_phys[i] = 0.0;
      dof_kind[3 * i] = dof_kind[3 * i + 1] = dof_kind[3 * i + 2] = kRigid;
    }
  phys_mass_total = before - moved;
  for (int b = 0; b < rigids->size(); ++b) phys_mass_total += rigids->mass(b);
  if (discretes) {
    discretes->set_rigid_bodies(rigids.get());
    std::vector<uint8_t> implicit(rigids->size(), 0);
    if (options.implicit_body_damping)
      for (int b = 0; b < rigids->size(); ++b) implicit[b] = rigids->free_body(b) ? 1 : 0;
    discretes->set_implicit_bodies(std::move(implicit));
  }
}

// Constraints: SPC dofs, then prescribed dofs (over any other kind).
void Simulation::Impl::classify_dofs() {
  for (const Spc& s : model.spcs)
    for (int d = 0; d < 3; ++d)
      if (s.dof[d]) dof_kind[3 * s.node + d] = kSpc;
  for (const PrescribedMotionNode& p : model.prescribed) dof_kind[3 * p.node + (p.dof - 1)] = kPrescribed;
}

void Simulation::Impl::set_initial_velocities() {
  for (const InitialVelocity& iv : model.initial_velocities)
    for (int d = 0; d < 3; ++d) v_half[3 * iv.node + d] = iv.v[d];
  for (int i = 0; i < 3 * nn; ++i)
    if (dof_kind[i] == kSpc) v_half[i] = 0.0;
  if (rigids) rigids->place(x.data(), v_half.data());
  v_now = v_half;
}

void Simulation::Impl::build_joints() {
  if (model.beams.empty()) return;
  if (!rigids) {
    const BeamElement& el = model.beams.front();
    throw SetupError(fmt::format("{}:{}: *ELEMENT_BEAM {}: a 6-DOF joint must connect two rigid bodies and "
                                 "the model has none",
                                 el.loc.file, el.loc.line, el.id));
  }
  joints = std::make_unique<JointSet>(model, *rigids);
  joint_moments.assign(rigids->size(), Eigen::Vector3d::Zero());
}

// Every end of a discrete element has mass, or its motion is imposed.
void Simulation::Impl::check_discrete_nodes() const {
  if (!discretes) return;
  for (int e = 0; e < discretes->size(); ++e)
    for (int k = 0; k < 2; ++k) {
      const int32_t n = discretes->node(e, k);
      const bool driven = dof_kind[3 * n] != kFree && dof_kind[3 * n + 1] != kFree && dof_kind[3 * n + 2] != kFree;
      if (mass[n] > 0.0 || driven) continue;  // a massless node whose motion is imposed is fine
      const DiscreteElement& el = model.discretes[e];
      throw SetupError(fmt::format("{}:{}: *ELEMENT_DISCRETE {}: node {} has no mass (give it an "
                                   "*ELEMENT_MASS or attach it to an element or rigid body)",
                                   el.loc.file, el.loc.line, el.id, model.node_ids[n]));
    }
}

// A deflection-limited discrete element joins two free nodes with mass, at most one per node.
void Simulation::Impl::check_deflection_limits() const {
  if (!deflection_limits_on()) return;
  std::vector<int> limited_at(nn, -1);
  for (size_t e = 0; e < model.discretes.size(); ++e) {
    const DiscreteElement& el = model.discretes[e];
    const SectionDiscrete& sec = model.discrete_sections[model.parts[el.part].section_discrete];
    if (sec.cdl <= 0.0 && sec.tdl <= 0.0) continue;
    for (int32_t n : {el.n1, el.n2}) {
      const bool free = dof_kind[3 * n] == kFree && dof_kind[3 * n + 1] == kFree && dof_kind[3 * n + 2] == kFree;
      if (!free || mass[n] <= 0.0)
        throw SetupError(fmt::format("{}:{}: *ELEMENT_DISCRETE {}: a deflection limit (CDL/TDL of *SECTION_DISCRETE "
                                     "{}) needs two free nodes with mass; node {} is constrained, driven or on a "
                                     "rigid body",
                                     el.loc.file, el.loc.line, el.id, sec.id, model.node_ids[n]));
      if (limited_at[n] >= 0)
        throw SetupError(fmt::format("{}:{}: *ELEMENT_DISCRETE {}: node {} already has a deflection-limited "
                                     "element ({}); LS-DYNA allows one per node",
                                     el.loc.file, el.loc.line, el.id, model.node_ids[n],
                                     model.discretes[limited_at[n]].id));
      limited_at[n] = static_cast<int>(e);
    }
  }
}

// A node that nothing gives mass cannot move under forces; imposed motion still acts.
void Simulation::Impl::ground_massless_nodes() {
  for (int i = 0; i < nn; ++i)
    if (mass[i] <= 0.0 && dof_kind[3 * i] != kRigid) {
      for (int d = 0; d < 3; ++d)
        if (dof_kind[3 * i + d] == kFree) dof_kind[3 * i + d] = kSpc;
      mass[i] = 0.0;
    }
}

// DT2MS < 0: elements whose step TSSFAC*dt_e is below TSSFAC*|DT2MS| get mass so that their
// step equals the target (dt_e scales with sqrt(density)). Done once, in the reference state.
void Simulation::Impl::apply_mass_scaling() {
  if (dt_target_ms <= 0.0) return;
  const double tssfac = model.timestep.tssfac;
  std::vector<double> steps;
  for (SolidBatch& B : batches) {
    B.element_steps(X.data(), steps);
    for (int e = 0; e < B.size(); ++e) {
      const double dte = tssfac * steps[e];
      if (dte >= dt_target_ms) continue;
      const double factor = (dt_target_ms / dte) * (dt_target_ms / dte);
      const double extra = (factor - 1.0) * B.node_mass(e);
      B.set_mass_scale(e, factor);
      for (int k = 0; k < B.nodes_per_element(); ++k) {
        mass[B.nodes(e)[k]] += extra;
        added += extra;
      }
    }
  }
}

// The providers in their fixed order (batches, discrete elements, body loads, joints, contacts), sorted
// by route, and the unit list of the element pass.
void Simulation::Impl::build_force_providers() {
  auto add = [&](std::unique_ptr<ForceProvider> p) {
    providers.push_back(p.get());
    adapters.push_back(std::move(p));
  };
  for (size_t b = 0; b < batches.size(); ++b) add(std::make_unique<SolidBatchForces>(batches[b], static_cast<int32_t>(b)));
  if (discretes) add(std::make_unique<DiscreteForces>(*discretes));
  body_loads = std::make_unique<BodyLoads>(model);
  providers.push_back(body_loads.get());
  if (joints) add(std::make_unique<JointForces>(*joints, *rigids, joint_moments));
  if (contacts) providers.push_back(contacts.get());
  limits.assign(providers.size(), StepLimit{});
  for (size_t p = 0; p < providers.size(); ++p) {
    const int ip = static_cast<int>(p);
    switch (providers[p]->route()) {
      case ForceProvider::Route::Rows:
        row_providers.push_back(ip);
        if (providers[p]->work_units() == 0) beside.push_back(ip);
        for (int u = 0; u < providers[p]->work_units(); ++u) units.emplace_back(ip, u);
        break;
      case ForceProvider::Route::Field: field_providers.push_back(ip); break;
      case ForceProvider::Route::Assembled: assembled_providers.push_back(ip); break;
    }
  }
}

// The node -> row table of the assembly: each node's rows in provider and row order.
void Simulation::Impl::build_gather_table() {
  std::vector<int64_t> count(nn + 1, 0);
  for (int p : row_providers)
    for (int64_t r = 0; r < providers[p]->row_count(); ++r) ++count[providers[p]->row_node(r) + 1];
  gather_ptr.assign(nn + 1, 0);
  for (int i = 0; i < nn; ++i) gather_ptr[i + 1] = gather_ptr[i] + count[i + 1];
  gather_src.resize(gather_ptr[nn]);
  std::vector<int64_t> fill(gather_ptr.begin(), gather_ptr.end() - 1);
  for (int p : row_providers)
    for (int64_t r = 0; r < providers[p]->row_count(); ++r)
      gather_src[fill[providers[p]->row_node(r)]++] = providers[p]->row(r);
}

}  // namespace neckdyn
