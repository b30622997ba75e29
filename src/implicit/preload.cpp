// The preload phase: explicit dynamic relaxation (*CONTROL_DYNAMIC_RELAXATION IDRFLG = 1) on the
// Simulation's own cycle. Every cycle the velocities are multiplied by DRFCTR; every NRCYCK
// cycles the kinetic energy (LS-DYNA: the distortional kinetic energy; the same for a model
// that cannot move as a whole, docs/keywords.md) is compared with its peak so far, and the phase has
// converged when the ratio is at most DRTOL. The transient then starts from that state at t = 0
// (as in LS-DYNA), with the curves of the transient.
#include "neckdyn/implicit/preload.hpp"

#include "neckdyn/implicit/static_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

namespace neckdyn {

std::vector<bool> load_curves(const Model& m) {
  std::vector<bool> load(m.curves.size(), false);
  for (const BodyLoad& b : m.body_loads)
    if (b.curve >= 0) load[b.curve] = true;
  for (const PrescribedMotionNode& p : m.prescribed)
    if (p.curve >= 0) load[p.curve] = true;
  for (const PrescribedMotionRigid& p : m.prescribed_rigid)
    if (p.curve >= 0) load[p.curve] = true;
  return load;
}

std::vector<Curve> phase_curves(const Model& m, bool preload) {
  const std::vector<bool> load = load_curves(m);
  std::vector<Curve> curves = m.curves;
  for (size_t i = 0; i < curves.size(); ++i) {
    if (!load[i]) continue;  // material and activation curves act in both phases
    const int sidr = curves[i].sidr;
    const bool acts = preload ? sidr >= 1 : sidr != 1;
    if (acts) continue;
    std::fill(curves[i].o.begin(), curves[i].o.end(), 0.0);
    curves[i].offo = 0.0;
  }
  return curves;
}

bool preload_requested(const Model& m) {
  const ControlDynamicRelaxation& d = m.dynamic_relaxation;
  if (d.idrflg == 1 || d.idrflg == 5) return true;
  if (d.idrflg == -999) return false;
  const std::vector<bool> load = load_curves(m);
  for (size_t i = 0; i < m.curves.size(); ++i)
    if (load[i] && m.curves[i].sidr >= 1) return true;
  return false;
}

namespace {

using Clock = std::chrono::steady_clock;

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

namespace {

std::unique_ptr<std::FILE, FileCloser> open_csv(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> csv;
  if (path.empty()) return csv;
  csv.reset(std::fopen(path.c_str(), "w"));
  if (!csv) throw SolverError(fmt::format("cannot write {}", path));
  return csv;
}

void print_static(const StaticSolveResult& r) {
  std::fprintf(stderr,
               "preload: implicit statics converged: %d load step(s), %d Newton iteration(s), %d tangent(s) of %d "
               "force passes; %d unknowns, %lld nonzeros (upper triangle), CHOLMOD factor %.4g nonzeros, peak "
               "memory %.1f MiB; wall %.2f s (tangents %.2f s, factor and solve %.2f s)\n",
               r.steps, r.iterations, r.tangents, r.colours, r.unknowns, static_cast<long long>(r.nonzeros),
               r.factor_nonzeros, r.factor_memory / 1048576.0, r.wall, r.tangent_wall, r.factor_wall);
}

}  // namespace

PreloadResult run_preload(Simulation& sim, const PreloadOptions& options) {
  PreloadResult res;
  const Model& m = sim.model();
  const ControlDynamicRelaxation& d = m.dynamic_relaxation;
  if (m.implicit.imflag == 1) {  // the whole analysis is static: to ENDTIM, no transient after
    auto csv = open_csv(options.csv);
    StaticSolveOptions so;
    so.t_end = m.termination.endtim;
    so.quiet = options.quiet;
    so.csv = csv.get();
    const StaticSolveResult r = solve_static(sim, m.implicit, so);
    if (!options.quiet) print_static(r);
    res.ran = res.converged = true;
    res.time = so.t_end;
    res.wall = r.wall;
    res.iterations = r.iterations;
    return res;
  }
  if (!preload_requested(m)) return res;
  res.ran = true;
  const auto start = Clock::now();
  const double tssfac = m.timestep.tssfac;
  const std::vector<Curve> transient = phase_curves(m, false);
  auto csv = open_csv(options.csv);

  if (d.idrflg == 5) {  // the implicit static solve of the preload phase, to DRTERM (default 1)
    StaticSolveOptions so;
    so.t_end = d.drterm > 0.0 ? d.drterm : 1.0;
    so.quiet = options.quiet;
    so.csv = csv.get();
    sim.set_curves(phase_curves(m, true));
    const StaticSolveResult r = solve_static(sim, m.implicit, so);
    sim.set_curves(transient);
    sim.restart_at_rest();
    if (!options.quiet) {
      print_static(r);
      std::fprintf(stderr, "preload: the transient starts from this state at t = 0\n");
    }
    res.converged = true;
    res.time = so.t_end;
    res.iterations = r.iterations;
    res.wall = std::chrono::duration<double>(Clock::now() - start).count();
    return res;
  }
  if (csv) {
    std::fprintf(csv.get(), "phase,cycle,time,kinetic_energy,peak,ratio\n");
    std::fflush(csv.get());
  }
  const double tssfdr = d.tssfdr > 0.0 ? d.tssfdr : tssfac;
  if (!options.quiet)
    std::fprintf(stderr,
                 "preload: dynamic relaxation (IDRFLG %d): DRTOL %.3g, DRFCTR %.6g, check every %d cycles, TSSFDR "
                 "%.3g%s\n",
                 d.idrflg, d.drtol, d.drfctr, d.nrcyck, tssfdr,
                 d.drterm > 0.0 ? fmt::format(", DRTERM {:.6g}", d.drterm).c_str() : "");

  sim.set_curves(phase_curves(m, true));
  sim.set_time_step_factor(tssfdr);
  sim.restart_at_rest();  // the force pass at t = 0 with the curves of the phase
  sim.set_time_step_factor(tssfdr);
  double peak = 0.0;
  auto last_print = start;
  while (true) {
    sim.step();
    sim.damp_velocities(d.drfctr);
    const double ke = sim.half_step_kinetic_energy();
    peak = std::max(peak, ke);
    const int64_t n = sim.cycle();
    const bool at_term = d.drterm > 0.0 && sim.time() >= d.drterm * (1.0 - 1e-12);
    if (n % d.nrcyck == 0 || at_term) {
      res.ratio = peak > 0.0 ? ke / peak : 0.0;
      if (csv) {
        std::fprintf(csv.get(), "dr,%lld,%.9e,%.9e,%.9e,%.9e\n", static_cast<long long>(n), sim.time(), ke, peak,
                     res.ratio);
        std::fflush(csv.get());
      }
      const auto now = Clock::now();
      if (!options.quiet && std::chrono::duration<double>(now - last_print).count() > 3.0) {
        last_print = now;
        std::fprintf(stderr, "preload: cycle %9lld  t %.5e  kinetic energy %.4e (%.3e of its peak)\n",
                     static_cast<long long>(n), sim.time(), ke, res.ratio);
      }
      if (n % d.nrcyck == 0 && res.ratio <= d.drtol) {
        res.converged = true;
        break;
      }
    }
    if (at_term) break;
    if (d.drterm <= 0.0 && n >= options.max_cycles)
      throw SolverError(fmt::format(
          "{}:{}: *CONTROL_DYNAMIC_RELAXATION: not converged within {} cycles (t = {:.6g}, kinetic energy / "
          "peak = {:.4g} > DRTOL = {:.4g}); give DRTERM to end the phase at a time, or a larger DRTOL "
          "or smaller DRFCTR",
          d.file, d.line, n, sim.time(), res.ratio, d.drtol));
  }
  res.cycles = sim.cycle();
  res.time = sim.time();
  sim.set_curves(transient);
  sim.set_time_step_factor(tssfac);
  sim.restart_at_rest();
  res.wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (!options.quiet) {
    if (res.converged)
      std::fprintf(stderr,
                   "preload: converged after %lld cycles (t = %.6g, kinetic energy / peak %.3e <= DRTOL), wall "
                   "%.2f s; the transient starts from this state at t = 0\n",
                   static_cast<long long>(res.cycles), res.time, res.ratio, res.wall);
    else
      std::fprintf(stderr,
                   "preload: DRTERM = %.6g reached after %lld cycles before DRTOL (ratio %.3e); the transient starts "
                   "from this state at t = 0\n",
                   d.drterm, static_cast<long long>(res.cycles), res.ratio);
  }
  return res;
}

}  // namespace neckdyn
