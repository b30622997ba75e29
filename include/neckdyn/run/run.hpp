// Running a deck end to end: read, set up, loop, write the run folder (docs/outputs.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "neckdyn/output/d3plot.hpp"

namespace neckdyn {

struct RunConfig {
  std::string deck;
  std::string out_dir;  // empty: "<deck stem>.out" beside the current directory
  int threads = 0;      // 0: OpenMP default
  bool quiet = false;   // no progress lines
  bool explicit_damping = false;  // --explicit-damping: SimulationOptions::implicit_body_damping off
  std::vector<std::pair<std::string, std::string>> overrides;  // --set NAME=VALUE
  D3plotOptions d3plot;          // --d3plot-double, --d3plot-max-mb
  std::string corridors;         // --corridors: the report's corridor file (docs/outputs.md, report.html)
};

// Exit codes (docs/cli.md): 0 normal termination, 2 input error (nothing run), 3 numerical
// failure, 4 an output could not be written, 128 + signal after SIGINT / SIGTERM.
int run_deck_command(const RunConfig& config);

// Parse and set up only; print counts, masses, the smallest element step and an estimate.
int check_deck_command(const RunConfig& config);

}  // namespace neckdyn
