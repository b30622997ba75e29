// Neck-model outputs of a run folder (docs/outputs.md): kinematics.csv (head and T1 motion and
// the occipital-condyle loads at exact multiples of $NECKDYN KINEMATICS_DT) when the deck names
// the head and T1 bodies, and muscles.csv (peak strain and energy per muscle and side) when it
// names muscle parts. Both come from the $NECKDYN directives stored in Model::neck.
#pragma once

#include <memory>
#include <string>

#include "neckdyn/output/writer.hpp"

namespace neckdyn {

// A writer of the run folder that looks at every cycle (due() is always true): write() after
// construction (t = 0) and after every step(); finish(): the last kinematics rows and
// muscles.csv, on any ending.
class NeckOutputs final : public OutputWriter {
 public:
  NeckOutputs(const std::string& dir, const Simulation& sim);
  ~NeckOutputs() override;
  bool due(double) override { return true; }
  void write(const Simulation& sim) override;
  void finish(const Simulation& sim) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace neckdyn
