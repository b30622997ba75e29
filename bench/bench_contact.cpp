// neckdyn_bench_contact: cost of penalty contact per contact node-cycle, search and force
// separately (ContactSet's own timers), and the whole step, for
//   press: an N x N x N Ogden block (N = 40, or NECKDYN_BENCH_N) pressed onto a rigid shell
//          plane (nodes-to-surface, slave = the block's exterior nodes);
//   layer: a layer of 2 x 2 Ogden blocks of N/2 x N/2 x N/4 elements in one part, moving
//          towards each other (single-surface contact over the part's exterior).
// The model is filled in memory; outputs are not timed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <vector>

#include "neckdyn/contact/contact_set.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace {

using namespace neckdyn;

const int kN = [] {
  const char* e = std::getenv("NECKDYN_BENCH_N");
  const int n = e ? std::atoi(e) : 40;
  return n >= 4 && n <= 200 ? n : 40;
}();
constexpr double kH = 0.001;  // element size (m)
constexpr int kWarmupSteps = 20;

int32_t add_node(Model& m, double x, double y, double z) {
  const int32_t i = static_cast<int32_t>(m.node_x.size());
  m.node_ids.push_back(i + 1);
  m.node_x.push_back({x, y, z});
  m.node_index.emplace(i + 1, i);
  return i;
}

// An nx x ny x nz block of part `part` at (x0, y0, z0) with velocity v.
void add_block(Model& m, int part, int nx, int ny, int nz, double x0, double y0, double z0, const double v[3]) {
  const int32_t base = static_cast<int32_t>(m.node_x.size());
  auto nid = [&](int i, int j, int k) { return base + i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int32_t n = add_node(m, x0 + i * kH, y0 + j * kH, z0 + k * kH);
        m.initial_velocities.push_back(InitialVelocity{n, {v[0], v[1], v[2]}});
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        SolidElement e;
        e.id = static_cast<int64_t>(m.solids.size()) + 1;
        e.part = part;
        e.nodes = {nid(i, j, k),     nid(i + 1, j, k),     nid(i + 1, j + 1, k),     nid(i, j + 1, k),
                   nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)};
        m.solids.push_back(e);
      }
}

Model base_model() {
  Model m;
  m.title = "neckdyn_bench_contact";
  m.deck_path = "<memory>";
  Material og;
  og.id = 1;
  og.keyword = "*MAT_OGDEN_RUBBER";
  MatOgden o;
  o.rho = 1060.0;
  o.pr = 0.495;
  o.nterms = 2;
  o.mu[0] = 28643.0;
  o.alpha[0] = 12.0;
  o.mu[1] = 172000.0;
  o.alpha[1] = 0.5;
  og.data = o;
  m.materials.push_back(og);
  SectionSolid sec;
  sec.id = 1;
  sec.elform = 1;
  m.sections.push_back(sec);
  m.hourglass_default.ihq = 4;
  m.termination.endtim = 1.0e9;
  m.termination.endcyc = 1000000000;
  m.termination.given = true;
  return m;
}

Model press_model() {
  Model m = base_model();
  Part block;
  block.id = 1;
  block.section = 0;
  block.material = 0;
  m.parts.push_back(block);
  const double v[3] = {0.0, 0.0, -0.5};
  add_block(m, 0, kN, kN, kN, 0.0, 0.0, 0.0, v);
  // The rigid plane: N x N shells of the block's size under it, 1 mm thick, its contact surface
  // at z = 0 (the block's bottom), all dofs held.
  Material rig;
  rig.id = 2;
  rig.keyword = "*MAT_RIGID";
  rig.data = MatRigid{1000.0, 1.0e9, 0.3, 1.0, 7, 7};
  m.materials.push_back(rig);
  SectionShell ss;
  ss.id = 2;
  ss.t = {kH, kH, kH, kH};
  m.shell_sections.push_back(ss);
  Part plane;
  plane.id = 2;
  plane.section_shell = 0;
  plane.material = 1;
  m.parts.push_back(plane);
  const int np = kN + 2;
  const int32_t b = static_cast<int32_t>(m.node_x.size());
  for (int j = 0; j <= np; ++j)
    for (int i = 0; i <= np; ++i) add_node(m, (i - 1) * kH, (j - 1) * kH, -0.5 * kH);
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < np; ++i) {
      ShellElement e;
      e.id = static_cast<int64_t>(m.shells.size()) + 1;
      e.part = 1;
      e.nodes = {b + i + (np + 1) * j, b + i + 1 + (np + 1) * j, b + i + 1 + (np + 1) * (j + 1),
                 b + i + (np + 1) * (j + 1)};
      e.thickness = ss.t;
      m.shells.push_back(e);
    }
  ContactInterface c;
  c.type = ContactInterface::Type::NodesToSurface;
  c.keyword = "*CONTACT_AUTOMATIC_NODES_TO_SURFACE";
  c.slave = ContactSide{ContactSide::Kind::Part, 0};
  c.master = ContactSide{ContactSide::Kind::Part, 1};
  m.contacts.push_back(c);
  return m;
}

Model layer_model() {
  Model m = base_model();
  Part layer;
  layer.id = 1;
  layer.section = 0;
  layer.material = 0;
  m.parts.push_back(layer);
  const int n = kN / 2, nz = std::max(2, kN / 4);
  const double gap = 0.05 * kH, side = n * kH + gap;
  for (int bj = 0; bj < 2; ++bj)
    for (int bi = 0; bi < 2; ++bi) {
      const double v[3] = {bi == 0 ? 0.5 : -0.5, bj == 0 ? 0.5 : -0.5, 0.0};  // towards the centre
      add_block(m, 0, n, n, nz, bi * side, bj * side, 0.0, v);
    }
  ContactInterface c;
  c.type = ContactInterface::Type::SingleSurface;
  c.keyword = "*CONTACT_AUTOMATIC_SINGLE_SURFACE";
  c.slave = ContactSide{ContactSide::Kind::Part, 0};
  m.contacts.push_back(c);
  return m;
}

// Arguments: case (0 press, 1 layer), threads.
void BM_Contact(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  try {
    const Model model = which == 0 ? press_model() : layer_model();
    SimulationOptions opt;
    opt.threads = threads;
    Simulation sim(model, opt);
    for (int i = 0; i < kWarmupSteps; ++i) sim.step();
    const ContactSet& cs = *sim.contacts();
    const double s0 = cs.search_seconds(), f0 = cs.force_seconds();
    const int64_t n0 = cs.searches();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) sim.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Contact nodes: the slave nodes of every pass (the block's exterior / the layer's surface).
    const double cycles = static_cast<double>(state.iterations());
    const double nodes = static_cast<double>(cs.slave_node_count());
    state.counters["contact_nodes"] = nodes;
    state.counters["search_ns/node-cycle"] = (cs.search_seconds() - s0) * 1e9 / (nodes * cycles);
    state.counters["force_ns/node-cycle"] = (cs.force_seconds() - f0) * 1e9 / (nodes * cycles);
    state.counters["step_ns/node-cycle"] = wall * 1e9 / (nodes * cycles);
    state.counters["searches/cycle"] = static_cast<double>(cs.searches() - n0) / cycles;
    state.counters["in_contact"] = static_cast<double>(cs.result(0).contacts);
    state.counters["elements"] = static_cast<double>(model.solids.size());
    state.counters["threads"] = threads;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void ContactArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"layer", "threads"});
  for (int which : {0, 1})
    for (int threads : {1, 2}) b->Args({which, threads});
}
BENCHMARK(BM_Contact)->Apply(ContactArgs)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
