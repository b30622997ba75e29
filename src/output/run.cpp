#include "neckdyn/output/run.hpp"

#include <omp.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "neckdyn/analysis/report.hpp"
#include "neckdyn/analysis/score.hpp"

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/implicit/preload.hpp"
#include "neckdyn/output/file.hpp"
#include "neckdyn/output/writers.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kNormal = " N o r m a l    t e r m i n a t i o n";
constexpr const char* kError = " E r r o r   t e r m i n a t i o n";

std::string default_out_dir(const std::string& deck) {
  return fs::path(deck).stem().string() + ".out";
}

void print_deck_errors(const DeckError& e) {
  for (const DeckDiagnostic& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.format().c_str());
  std::fprintf(stderr, "%zu error(s) in the deck; nothing was run.\n", e.diagnostics().size());
}

// Reads the deck; on errors prints them all and returns false.
bool load(const RunConfig& cfg, Model& model) {
  try {
    ReadOptions opt;
    opt.parameter_overrides = cfg.overrides;
    model = read_deck(cfg.deck, opt);
    return true;
  } catch (const DeckError& e) {
    print_deck_errors(e);
    return false;
  }
}

std::string human_seconds(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

nlohmann::json parameters_json(const Model& m) {
  nlohmann::json p = nlohmann::json::object();
  for (const Parameter& par : m.parameters) {
    if (par.type == 'C') p[par.name] = par.value;
    else if (par.type == 'I') p[par.name] = static_cast<int64_t>(std::llround(par.number));
    else p[par.name] = par.number;
  }
  return p;
}

struct RunRecord {
  std::string deck, status = "running", message;
  int threads = 1;
  bool implicit_damping = true;
  int64_t cycles = 0;
  double dt_min = 0, dt_max = 0, wall = 0, max_energy_error = 0, end_time = 0, added_mass = 0;
  double d3plot_write = 0;  // wall time spent writing d3plot states
  nlohmann::json parameters;
  nlohmann::json injury;  // Nij / NIC from kinematics.csv (neck model runs), null otherwise
  // Atomically (write_file_atomically): a reader sees the previous record or this one.
  void write(const std::string& dir) const {
    nlohmann::json j;
    j["deck"] = deck;
    j["version"] = NECKDYN_VERSION;
    j["parameters"] = parameters;
    j["threads"] = threads;
    j["body_damping"] = implicit_damping ? "semi-implicit" : "explicit";
    j["cycles"] = cycles;
    j["dt_min"] = dt_min;
    j["dt_max"] = dt_max;
    j["end_time"] = end_time;
    j["wall_time_s"] = wall;
    j["d3plot_write_s"] = d3plot_write;
    j["status"] = status;
    if (!message.empty()) j["message"] = message;
    j["max_energy_error"] = max_energy_error;
    j["added_mass"] = added_mass;
    if (!injury.is_null()) j["injury"] = injury;
    write_file_atomically(dir + "/run.json", j.dump(2) + "\n");
  }
};

// SIGINT / SIGTERM: the first asks the loop to stop at the end of the cycle (the outputs are
// then written as for any other ending); a second one ends the process at once.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal != 0) {
    constexpr char msg[] = "\nneckdyn: second signal, stopping now\n";
    [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  g_stop_signal = sig;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking write returns, the loop sees the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

// The run folder's lock: an exclusive flock on DIR/.neckdyn.lock, held while the run writes the
// folder (the kernel releases it when the process ends, however it ends). The file holds the
// pid of the run that has it.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) : path_(dir + "/.neckdyn.lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(fmt::format("cannot create the lock file {}: {}", path_, std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[32] = "";
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      const std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("?");
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK)
        throw OutputError(fmt::format("the run folder {} is in use by another neckdyn run (pid {}); wait for "
                                      "it to end or choose another folder with -o",
                                      dir, pid.substr(0, pid.find_first_of("\n "))));
      throw OutputError(fmt::format("cannot lock {}: {}", path_, std::strerror(err)));
    }
    const std::string me = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
      // The lock holds without the pid; only the message of a second run loses it.
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Space held back on the run folder's file system for the last words of a run that filled it:
// released when a write fails, so that run.json can still say why the run ended.
class SpaceReserve {
 public:
  explicit SpaceReserve(const std::string& dir) : path_(dir + "/.neckdyn.reserve") {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return;
    const bool ok = ::posix_fallocate(fd, 0, kBytes) == 0;
    ::close(fd);
    if (!ok) release();
  }
  ~SpaceReserve() { release(); }
  void release() {
    if (!path_.empty()) ::unlink(path_.c_str());
    path_.clear();
  }

 private:
  static constexpr off_t kBytes = 256 * 1024;
  std::string path_;
};

// The run folder for a deck: it may exist (a folder) or be made; anything else is an error
// found before the set-up work.
std::string check_out_dir(const RunConfig& cfg) {
  const std::string dir = cfg.out_dir.empty() ? default_out_dir(cfg.deck) : cfg.out_dir;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw OutputError(fmt::format("cannot use {} as the run folder: it exists and is not a folder", dir));
  return dir;
}

}  // namespace

int run_deck_command(const RunConfig& cfg) {
  Model model;
  if (!load(cfg, model)) {
    std::fprintf(stderr, "%s\n", kError);
    return 2;
  }
  std::string dir;
  try {
    dir = check_out_dir(cfg);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
    return 2;
  }
  g_stop_signal = 0;
  install_stop_handlers();
  RunRecord rec;
  rec.deck = fs::absolute(cfg.deck).string();
  rec.parameters = parameters_json(model);
  rec.threads = cfg.threads > 0 ? cfg.threads : omp_get_max_threads();
  rec.implicit_damping = !cfg.explicit_damping;

  // Folder, lock and space reserve; OutputError here: nothing was run (exit 2).
  std::unique_ptr<FolderLock> lock;
  std::unique_ptr<SpaceReserve> reserve;
  auto open_folder = [&]() {
    make_output_folder(dir);
    lock = std::make_unique<FolderLock>(dir);
    reserve = std::make_unique<SpaceReserve>(dir);
  };

  std::unique_ptr<Simulation> sim;
  try {
    SimulationOptions so;
    so.threads = cfg.threads;
    so.implicit_body_damping = !cfg.explicit_damping;
    sim = std::make_unique<Simulation>(model, so);
  } catch (const SetupError& e) {
    std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
    return 2;
  } catch (const SolverError& e) {
    // A numerical failure of the first force pass: the run folder says so.
    std::fprintf(stderr, "error: %s\n", e.what());
    try {
      open_folder();
      rec.status = "error";
      rec.message = e.what();
      rec.write(dir);
    } catch (const OutputError& oe) {
      std::fprintf(stderr, "error: %s\n", oe.what());
    }
    std::fprintf(stderr, "%s\n", kError);
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory while setting the model up\n%s\n", kError);
    return 3;
  }

  std::unique_ptr<RunOutputs> out;
  try {
    open_folder();
    rec.write(dir);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
    return 2;
  }
  // The preload phase (*CONTROL_DYNAMIC_RELAXATION): the transient starts from its state.
  try {
    PreloadOptions po;
    po.quiet = cfg.quiet;
    po.csv = dir + "/preload.csv";
    run_preload(*sim, po);
  } catch (const SolverError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    rec.status = "error";
    rec.message = e.what();
    try {
      rec.write(dir);
    } catch (const OutputError& oe) {
      std::fprintf(stderr, "error: %s\n", oe.what());
    }
    std::fprintf(stderr, "%s\n", kError);
    return 3;
  }
  try {
    out = std::make_unique<RunOutputs>(dir, *sim, cfg.d3plot);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
    return 2;
  }

  const auto start = Clock::now();
  auto last_progress = start;
  const double endtim = model.termination.endtim;
  rec.dt_min = rec.dt_max = sim->initial_dt();
  int exit_code = 0;
  bool output_failed = false;
  auto output_failure = [&](const OutputError& e) {
    // Free the reserve first: the record below must still fit.
    reserve->release();
    output_failed = true;
    rec.status = "error";
    rec.message = e.what();
    exit_code = 4;
    std::fprintf(stderr, "error: %s\n", e.what());
  };
  if (!cfg.quiet)
    std::fprintf(stderr, "neckdyn %s: %s, %zu nodes, %zu solids, %d thread(s), dt0 = %.4g, end time %.4g\n",
                 NECKDYN_VERSION, cfg.deck.c_str(), model.node_x.size(), model.solids.size(), rec.threads,
                 sim->initial_dt(), endtim);
  try {
    out->sample(*sim);
    while (!sim->finished() && g_stop_signal == 0) {
      sim->step();
      rec.dt_min = std::min(rec.dt_min, sim->dt());
      rec.dt_max = std::max(rec.dt_max, sim->dt());
      out->sample(*sim);
      const auto now = Clock::now();
      if (!cfg.quiet && std::chrono::duration<double>(now - last_progress).count() > 3.0) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double frac = endtim > 0 ? sim->time() / endtim : 0.0;
        const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
        std::fprintf(stderr, "cycle %9lld  t %.5e  dt %.3e  %5.1f%%  eta %s  energy error %+.3f%%\n",
                     static_cast<long long>(sim->cycle()), sim->time(), sim->dt(), 100.0 * frac,
                     human_seconds(eta).c_str(), 100.0 * sim->energies().energy_error);
      }
    }
    if (g_stop_signal != 0) {
      const int sig = g_stop_signal;
      rec.status = "interrupted";
      rec.message = fmt::format("interrupted by {} at t = {:.6g}, cycle {}", signal_name(sig), sim->time(),
                                static_cast<long long>(sim->cycle()));
      exit_code = 128 + sig;
      std::fprintf(stderr, "%s; writing the outputs\n", rec.message.c_str());
    } else {
      rec.status = "normal";
    }
  } catch (const SolverError& e) {
    rec.status = "error";
    rec.message = e.what();
    exit_code = 3;
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (const OutputError& e) {
    output_failure(e);
  } catch (const std::bad_alloc&) {
    rec.status = "error";
    rec.message = fmt::format("out of memory at t = {:.6g}, cycle {}", sim->time(), static_cast<long long>(sim->cycle()));
    exit_code = 3;
    std::fprintf(stderr, "error: %s\n", rec.message.c_str());
  } catch (const std::exception& e) {
    rec.status = "error";
    rec.message = fmt::format("internal error at t = {:.6g}, cycle {}: {}", sim->time(),
                              static_cast<long long>(sim->cycle()), e.what());
    exit_code = 3;
    std::fprintf(stderr, "error: %s\n", rec.message.c_str());
  }
  auto fill_record = [&]() {
    rec.cycles = sim->cycle();
    rec.end_time = sim->time();
    rec.wall = std::chrono::duration<double>(Clock::now() - start).count();
    rec.max_energy_error = out->max_abs_energy_error();
    rec.added_mass = sim->added_mass();
    rec.d3plot_write = out->d3plot_seconds();
  };
  if (output_failed) {
    // The record first (the space just freed is for it), then whatever else still fits.
    fill_record();
    try {
      rec.write(dir);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
    }
  }
  try {
    out->finish(*sim);
  } catch (const OutputError& e) {
    if (!output_failed) output_failure(e);
    else std::fprintf(stderr, "error while writing the last outputs: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error while writing the last outputs: %s\n", e.what());
  }
  fill_record();
  // Neck injury criteria of the run (docs/injury.md), also for a run that stopped early.
  if (fs::exists(dir + "/kinematics.csv")) {
    try {
      rec.injury = nlohmann::json::parse(analysis::injury_json(dir + "/kinematics.csv").dump());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: no injury criteria in run.json: %s\n", e.what());
    }
  }
  reserve->release();
  try {
    rec.write(dir);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    if (exit_code == 0) exit_code = 4;
  }
  // report.html of a neck-model run (kinematics.csv), against --corridors or the deck's own; a
  // failure is reported, the run's ending stands.
  try {
    analysis::write_run_report(dir, cfg.corridors.empty() ? model.neck.corridors : cfg.corridors);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: no report.html: %s\n", e.what());
  }
  if (!cfg.quiet || exit_code != 0)
    std::fprintf(stderr, "%lld cycles, t = %.6g, wall %.2f s, max |energy error| %.3f%%, outputs in %s\n",
                 static_cast<long long>(rec.cycles), rec.end_time, rec.wall, 100.0 * rec.max_energy_error,
                 dir.c_str());
  std::fprintf(stderr, "%s\n", exit_code == 0 ? kNormal : kError);
  return exit_code;
}

int check_deck_command(const RunConfig& cfg) {
  Model model;
  if (!load(cfg, model)) return 2;
  try {
    SimulationOptions so;
    so.threads = cfg.threads;
    so.implicit_body_damping = !cfg.explicit_damping;
    Simulation sim(model, so);
    std::printf("deck: %s\n", cfg.deck.c_str());
    if (!model.title.empty()) std::printf("title: %s\n", model.title.c_str());
    std::printf("nodes: %zu, solid elements: %zu, discrete elements: %zu, point masses: %zu, rigid bodies: %d\n",
                model.node_x.size(), model.solids.size(), model.discretes.size(), model.point_masses.size(),
                sim.rigid_body_count());
    std::vector<int64_t> hexes(model.parts.size(), 0), wedges(model.parts.size(), 0);
    for (const SolidElement& el : model.solids)
      (el.shape == SolidShape::Hex8 ? hexes : wedges)[el.part]++;
    const auto parts = sim.part_results();
    std::printf("%-10s %-32s %10s %10s %14s\n", "part", "heading", "hexa", "wedges", "mass");
    for (size_t p = 0; p < model.parts.size(); ++p)
      std::printf("%-10lld %-32.32s %10lld %10lld %14.6g\n", static_cast<long long>(model.parts[p].id),
                  model.parts[p].heading.c_str(), static_cast<long long>(hexes[p]),
                  static_cast<long long>(wedges[p]), parts[p].mass);
    std::printf("total mass: %.6g (added by mass scaling: %.6g)\n", sim.total_mass(), sim.added_mass());
    const int32_t e = sim.initial_dt_element();
    if (e >= 0)
      std::printf("smallest step: %.6g (TSSFAC %.3g applied) in element %lld of part %lld\n", sim.initial_dt(),
                  model.timestep.tssfac, static_cast<long long>(model.solids[e].id),
                  static_cast<long long>(model.parts[model.solids[e].part].id));
    else if (sim.initial_dt_discrete() >= 0) {
      const DiscreteElement& d = model.discretes[sim.initial_dt_discrete()];
      std::printf("smallest step: %.6g (TSSFAC %.3g applied) in discrete element %lld of part %lld\n",
                  sim.initial_dt(), model.timestep.tssfac, static_cast<long long>(d.id),
                  static_cast<long long>(model.parts[d.part].id));
    } else
      std::printf("initial step: %.6g\n", sim.initial_dt());
    const double cycles = model.termination.endtim / sim.initial_dt();
    // Cost per element-cycle on one core, as measured (docs/performance.md, round 4, Intel Xeon
    // machine): one-point hexa 0.17 us (the whole cycle of the CMM main job per element; the 40^3
    // block: 0.14 us), selective-reduced hexa 1.5 us, wedge 1.1 us (bench/); discrete elements
    // and joints are negligible beside them. (The Zen 1 machine of rounds 1-3: 2.5x these.)
    double per_cycle = 0.0;
    for (const SolidElement& el : model.solids) {
      const Part& part = model.parts[el.part];
      if (part.section < 0 || std::holds_alternative<MatRigid>(model.materials[part.material].data)) continue;
      if (el.shape == SolidShape::Wedge6) per_cycle += 1.1e-6;
      else per_cycle += model.sections[part.section].elform == 2 ? 1.5e-6 : 0.17e-6;
    }
    const double wall = cycles * per_cycle;
    std::printf("end time: %.6g, estimated cycles: %.0f, estimated wall time: %s (one core)\n",
                model.termination.endtim, cycles, human_seconds(wall).c_str());
  } catch (const SetupError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory while setting the model up\n");
    return 3;
  }
  return 0;
}

}  // namespace neckdyn
