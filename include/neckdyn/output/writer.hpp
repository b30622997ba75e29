// The writer interface of the run folder. RunOutputs (writers.hpp) holds a list of writers and
// after every cycle asks each whether it is due at the current time; finish() is called once on
// any ending. A time-history database (glstat, matsum, nodout, elout, rbdout, deforc, jntforc)
// is one writer: it forms its record from the state once per output time and hands it to each
// of its forms, the CSV file and the LS-DYNA ASCII file, which only format it.
#pragma once

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

class OutputWriter {
 public:
  virtual ~OutputWriter() = default;
  // Whether the writer writes at time t; a writer with an interval advances its clock.
  virtual bool due(double t) = 0;
  // One block of the current state, committed (OutputFile::commit) before it returns.
  virtual void write(const Simulation& sim) = 0;
  // What is written once at the end of the run, on any ending.
  virtual void finish(const Simulation& sim) {}
};

// Interval bookkeeping: due at t = 0 and whenever t has reached the next multiple of dt (the
// first cycle at or past it, as LS-DYNA does).
class OutputClock {
 public:
  explicit OutputClock(double dt) : dt_(dt) {}
  bool enabled() const { return dt_ > 0.0; }
  bool due(double t);  // true once per interval; advances the clock

 private:
  double dt_;
  double next_ = 0.0;
};

// One file form of a database's record.
template <class Record>
class RecordForm {
 public:
  virtual ~RecordForm() = default;
  virtual void write(const Record& record) = 0;  // one block, committed
};

// A database: its clock, the function that forms its record from the state, and its forms in
// the order they are written.
template <class Record>
class Database final : public OutputWriter {
 public:
  using Former = std::function<Record(const Simulation&)>;
  Database(OutputClock clock, Former former) : clock_(clock), former_(std::move(former)) {}
  void add(std::unique_ptr<RecordForm<Record>> form) {
    if (form) forms_.push_back(std::move(form));
  }
  bool due(double t) override { return clock_.due(t); }
  void write(const Simulation& sim) override {
    const Record record = former_(sim);
    for (const auto& f : forms_) f->write(record);
  }

 private:
  OutputClock clock_;
  Former former_;
  std::vector<std::unique_ptr<RecordForm<Record>>> forms_;
};

// The records of the databases. Each holds the state it was formed from (`sim`, for what one
// form alone reads, such as LS-DYNA's global velocity) and the values the forms share, formed
// once.
struct GlstatRecord {  // glstat: energies
  const Simulation& sim;
  double t;
  Energies energies;
};

struct MatsumRecord {  // matsum: per-part sums
  const Simulation& sim;
  double t;
  std::vector<Simulation::PartResult> parts;
};

struct NodoutRecord {  // nodout: x, v, a of Model::outputs.history_nodes (the state's arrays)
  const Simulation& sim;
  double t;
};

struct EloutRecord {  // elout: Model::outputs.history_solids
  const Simulation& sim;
  double t;
  std::vector<Simulation::ElementResult> elements;
};

struct RbdoutRecord {  // rbdout: every rigid body
  const Simulation& sim;
  double t;
  std::vector<Simulation::RigidBodyResult> bodies;
};

struct DeforcRecord {  // deforc: the discrete elements `elements` (Model::discretes indices)
  const Simulation& sim;
  double t;
  const std::vector<int32_t>& elements;
  std::vector<Simulation::DiscreteResult> results;
};

struct JntforcRecord {  // jntforc: every 6-DOF joint
  const Simulation& sim;
  double t;
  std::vector<Simulation::JointResult> joints;
};

}  // namespace neckdyn
