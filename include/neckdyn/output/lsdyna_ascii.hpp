// LS-DYNA ASCII time-history files of the run folder: glstat, nodout, rbdout, deforc, matsum
// (no extension), in the column layout of LS-DYNA's own ASCII files (the l2a translator's
// format strings; docs/outputs.md, "LS-DYNA ASCII files", lists what is filled and the
// deviations). Each is a form of its database (writer.hpp), written at the same output times as
// the CSV form; each state block is committed, so a run that dies keeps what was written.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "neckdyn/output/writer.hpp"

namespace neckdyn {

// The two header lines every file starts with: the deck's title, the code version and the date
// (MM/DD/YYYY of the run's start).
struct LsdynaAsciiHeader {
  std::string title, date;
};
LsdynaAsciiHeader lsdyna_ascii_header(const Simulation& sim);

// The LS-DYNA ASCII form of each database: opened, with its header, when the deck gives the
// file's *DATABASE_* card and there is something to write (nodout: history nodes, rbdout: rigid
// bodies, deforc: discrete elements, `deforc_elements` in output order); null otherwise.
std::unique_ptr<RecordForm<GlstatRecord>> lsdyna_glstat(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header);
std::unique_ptr<RecordForm<MatsumRecord>> lsdyna_matsum(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header);
std::unique_ptr<RecordForm<NodoutRecord>> lsdyna_nodout(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header);
std::unique_ptr<RecordForm<RbdoutRecord>> lsdyna_rbdout(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header);
std::unique_ptr<RecordForm<DeforcRecord>> lsdyna_deforc(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header,
                                                        const std::vector<int32_t>& deforc_elements);

}  // namespace neckdyn
