#include "neckdyn/run/run.hpp"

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

// One `neckdyn run`: read -> set up -> open the run folder -> loop (simulate and sample the
// outputs) -> the last outputs -> injury criteria -> run.json and report.html -> exit code.
class RunDriver {
 public:
  explicit RunDriver(const RunConfig& cfg) : cfg_(cfg) {}

  int run() {
    if (!load(cfg_, model_)) {
      std::fprintf(stderr, "%s\n", kError);
      return 2;
    }
    try {
      dir_ = check_out_dir(cfg_);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
      return 2;
    }
    g_stop_signal = 0;
    install_stop_handlers();
    rec_.deck = fs::absolute(cfg_.deck).string();
    rec_.parameters = parameters_json(model_);
    rec_.threads = cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads();
    rec_.implicit_damping = !cfg_.explicit_damping;
    if (const int code = set_up(); code >= 0) return code;
    if (const int code = open_outputs(); code >= 0) return code;
    loop();
    finish_outputs();
    add_injury();
    write_record();
    write_report();
    if (!cfg_.quiet || exit_code_ != 0)
      std::fprintf(stderr, "%lld cycles, t = %.6g, wall %.2f s, max |energy error| %.3f%%, outputs in %s\n",
                   static_cast<long long>(rec_.cycles), rec_.end_time, rec_.wall, 100.0 * rec_.max_energy_error,
                   dir_.c_str());
    std::fprintf(stderr, "%s\n", exit_code_ == 0 ? kNormal : kError);
    return exit_code_;
  }

 private:
  // Folder, lock and space reserve.
  void open_folder() {
    make_output_folder(dir_);
    lock_ = std::make_unique<FolderLock>(dir_);
    reserve_ = std::make_unique<SpaceReserve>(dir_);
  }

  // The Simulation; -1 when it is set up, else the exit code (a numerical failure of the first
  // force pass is recorded in the run folder).
  int set_up() {
    try {
      SimulationOptions so;
      so.threads = cfg_.threads;
      so.implicit_body_damping = !cfg_.explicit_damping;
      sim_ = std::make_unique<Simulation>(model_, so);
    } catch (const SetupError& e) {
      std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
      return 2;
    } catch (const SolverError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      try {
        open_folder();
        rec_.status = "error";
        rec_.message = e.what();
        rec_.write(dir_);
      } catch (const OutputError& oe) {
        std::fprintf(stderr, "error: %s\n", oe.what());
      }
      std::fprintf(stderr, "%s\n", kError);
      return 3;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "error: out of memory while setting the model up\n%s\n", kError);
      return 3;
    }
    return -1;
  }

  // The run folder, the preload phase and the writers; -1 when open, else the exit code: 2 when
  // the folder or a writer cannot be made (nothing was run), 3 when the preload fails (its
  // history is in preload.csv, the record in run.json).
  int open_outputs() {
    try {
      open_folder();
      rec_.write(dir_);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
      return 2;
    }
    if (const int code = preload(); code >= 0) return code;
    try {
      out_ = std::make_unique<RunOutputs>(dir_, *sim_, cfg_.d3plot);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "error: %s\n%s\n", e.what(), kError);
      return 2;
    }
    return -1;
  }

  // The preload phase (*CONTROL_DYNAMIC_RELAXATION): the transient starts from its state.
  int preload() {
    try {
      PreloadOptions po;
      po.quiet = cfg_.quiet;
      po.csv = dir_ + "/preload.csv";
      run_preload(*sim_, po);
    } catch (const SolverError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      rec_.status = "error";
      rec_.message = e.what();
      try {
        rec_.write(dir_);
      } catch (const OutputError& oe) {
        std::fprintf(stderr, "error: %s\n", oe.what());
      }
      std::fprintf(stderr, "%s\n", kError);
      return 3;
    }
    return -1;
  }

  // An output that could not be written: the reserve is freed first, so that the record still
  // fits.
  void output_failure(const OutputError& e) {
    reserve_->release();
    output_failed_ = true;
    rec_.status = "error";
    rec_.message = e.what();
    exit_code_ = 4;
    std::fprintf(stderr, "error: %s\n", e.what());
  }

  void fail(const std::string& message) {
    rec_.status = "error";
    rec_.message = message;
    exit_code_ = 3;
    std::fprintf(stderr, "error: %s\n", message.c_str());
  }

  void progress(Clock::time_point now) {
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double endtim = model_.termination.endtim;
    const double frac = endtim > 0 ? sim_->time() / endtim : 0.0;
    const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
    std::fprintf(stderr, "cycle %9lld  t %.5e  dt %.3e  %5.1f%%  eta %s  energy error %+.3f%%\n",
                 static_cast<long long>(sim_->cycle()), sim_->time(), sim_->dt(), 100.0 * frac,
                 human_seconds(eta).c_str(), 100.0 * sim_->energies().energy_error);
  }

  // Cycles until the end time, a signal or a failure; the outputs sample every cycle.
  void loop() {
    start_ = Clock::now();
    auto last_progress = start_;
    rec_.dt_min = rec_.dt_max = sim_->initial_dt();
    if (!cfg_.quiet)
      std::fprintf(stderr, "neckdyn %s: %s, %zu nodes, %zu solids, %d thread(s), dt0 = %.4g, end time %.4g\n",
                   NECKDYN_VERSION, cfg_.deck.c_str(), model_.node_x.size(), model_.solids.size(), rec_.threads,
                   sim_->initial_dt(), model_.termination.endtim);
    try {
      out_->sample(*sim_);
      while (!sim_->finished() && g_stop_signal == 0) {
        sim_->step();
        rec_.dt_min = std::min(rec_.dt_min, sim_->dt());
        rec_.dt_max = std::max(rec_.dt_max, sim_->dt());
        out_->sample(*sim_);
        const auto now = Clock::now();
        if (!cfg_.quiet && std::chrono::duration<double>(now - last_progress).count() > 3.0) {
          last_progress = now;
          progress(now);
        }
      }
      if (g_stop_signal != 0) {
        const int sig = g_stop_signal;
        rec_.status = "interrupted";
        rec_.message = fmt::format("interrupted by {} at t = {:.6g}, cycle {}", signal_name(sig), sim_->time(),
                                   static_cast<long long>(sim_->cycle()));
        exit_code_ = 128 + sig;
        std::fprintf(stderr, "%s; writing the outputs\n", rec_.message.c_str());
      } else {
        rec_.status = "normal";
      }
    } catch (const SolverError& e) {
      fail(e.what());
    } catch (const OutputError& e) {
      output_failure(e);
    } catch (const std::bad_alloc&) {
      fail(fmt::format("out of memory at t = {:.6g}, cycle {}", sim_->time(), static_cast<long long>(sim_->cycle())));
    } catch (const std::exception& e) {
      fail(fmt::format("internal error at t = {:.6g}, cycle {}: {}", sim_->time(),
                       static_cast<long long>(sim_->cycle()), e.what()));
    }
  }

  void fill_record() {
    rec_.cycles = sim_->cycle();
    rec_.end_time = sim_->time();
    rec_.wall = std::chrono::duration<double>(Clock::now() - start_).count();
    rec_.max_energy_error = out_->max_abs_energy_error();
    rec_.added_mass = sim_->added_mass();
    rec_.d3plot_write = out_->d3plot_seconds();
  }

  // The last outputs, on any ending. After a failed write the record goes first (the space just
  // freed is for it), then whatever else still fits.
  void finish_outputs() {
    if (output_failed_) {
      fill_record();
      try {
        rec_.write(dir_);
      } catch (const OutputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
      }
    }
    try {
      out_->finish(*sim_);
    } catch (const OutputError& e) {
      if (!output_failed_) output_failure(e);
      else std::fprintf(stderr, "error while writing the last outputs: %s\n", e.what());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error while writing the last outputs: %s\n", e.what());
    }
    fill_record();
  }

  // Neck injury criteria of the run (docs/injury.md), also for a run that stopped early.
  void add_injury() {
    if (!fs::exists(dir_ + "/kinematics.csv")) return;
    try {
      rec_.injury = nlohmann::json::parse(analysis::injury_json(dir_ + "/kinematics.csv").dump());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: no injury criteria in run.json: %s\n", e.what());
    }
  }

  void write_record() {
    reserve_->release();
    try {
      rec_.write(dir_);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      if (exit_code_ == 0) exit_code_ = 4;
    }
  }

  // report.html of a neck-model run (kinematics.csv), against --corridors or the deck's own; a
  // failure is reported, the run's ending stands.
  void write_report() {
    try {
      analysis::write_run_report(dir_, cfg_.corridors.empty() ? model_.neck.corridors : cfg_.corridors);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: no report.html: %s\n", e.what());
    }
  }

  const RunConfig& cfg_;
  Model model_;
  std::string dir_;
  RunRecord rec_;
  std::unique_ptr<FolderLock> lock_;
  std::unique_ptr<SpaceReserve> reserve_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<RunOutputs> out_;
  Clock::time_point start_;
  int exit_code_ = 0;
  bool output_failed_ = false;
};

}  // namespace

int run_deck_command(const RunConfig& cfg) { return RunDriver(cfg).run(); }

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
    // Cost per element-cycle on one core, the figures of docs/performance.md (its Intel Xeon
    // machine): one-point hexa 0.17 us (the whole cycle of the CMM main job per element; the 40^3
    // block: 0.14 us), selective-reduced hexa 1.5 us, wedge 1.1 us (bench/); discrete elements
    // and joints are negligible beside them.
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
