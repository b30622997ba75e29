// The outputs of the run folder: RunOutputs and its writers (the interface: writer.hpp). A writer
// writes when its interval is due (at t = 0 and at the first cycle at or past each multiple of
// its DT, as LS-DYNA does) and commits each block, so a run that dies keeps its history.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "neckdyn/output/d3plot.hpp"
#include "neckdyn/output/file.hpp"
#include "neckdyn/output/writer.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

// A CSV file written incrementally, checked (OutputFile): after a failed flush it holds whole
// rows only and OutputError names it.
class CsvFile {
 public:
  CsvFile(const std::string& path, const std::string& header);
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  void write(const std::string& text);  // one or more complete lines
  void flush();                         // commit the lines written since the last flush
  void close();                         // flush and close, checked

 private:
  OutputFile f_;
};

// All outputs of a run folder (docs/outputs.md): glstat, matsum, nodout, elout, rbdout (rigid
// bodies, when the model has any), deforc (discrete elements, all of them or the
// *DATABASE_HISTORY_DISCRETE ones, when the model has any), elements.csv, and the VTU states and
// the d3plot family at the *DATABASE_BINARY_D3PLOT interval.
class RunOutputs {
 public:
  RunOutputs(const std::string& dir, const Simulation& sim, const D3plotOptions& d3plot = {});
  ~RunOutputs();
  void sample(const Simulation& sim);  // call after construction and after every step()
  void finish(const Simulation& sim);  // elements.csv and a last state; call on any ending
  // Largest |energy_error| at the glstat times once the energies reach 1 % of their peak.
  double max_abs_energy_error() const;
  double d3plot_seconds() const;  // wall time spent writing d3plot states (0 without d3plot)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes one VTK XML unstructured-grid file of the current state (ParaView opens it), atomically.
void write_vtu(const std::string& path, const Simulation& sim);

// Makes `dir` (and its parents) unless it is a folder already; OutputError when it is a file or
// cannot be made.
void make_output_folder(const std::string& dir);

}  // namespace neckdyn
