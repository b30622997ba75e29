// The error types that cross areas, and NECKDYN_ASSERT. Header only, below every area: the
// elements, the solver, the outputs and the run driver include it for their errors.
//
// Two channels:
// - located errors, the user's to fix: SetupError (the model cannot be set up, exit 2),
//   SolverError (a numerical failure of the run, exit 3), OutputError (an output that could not
//   be written, exit 4); a failing solid element is also given as data (ElementFailure), so that
//   no caller reads it out of the message;
// - NECKDYN_ASSERT: a precondition of the library's own code that does not hold (a bug, not
//   bad input), always checked, reported with the file and line of the check (InternalError).
//
// The errors of one area and its command stay there: DeckError (include/neckdyn/deck/reader.hpp,
// all the diagnostics of a deck), BuildError, GeometryError, TableError, ScoreError,
// SummarizeError, ExpressionError.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace neckdyn {

// What went wrong with a solid element.
enum class ElementFailureKind : uint8_t {
  ReferenceVolume,  // zero or negative volume in the reference configuration (set-up)
  NegativeVolume,   // zero or negative Jacobian in the run (an inverted element)
  NonFiniteStress   // a stress that is not finite (NaN or infinite)
};

inline const char* to_string(ElementFailureKind k) {
  switch (k) {
    case ElementFailureKind::ReferenceVolume: return "negative or zero reference volume";
    case ElementFailureKind::NegativeVolume: return "negative volume";
    case ElementFailureKind::NonFiniteStress: return "non-finite stress (NaN)";
  }
  return "element failure";
}

// A failing solid element: its batch (index into the solver's solid batches, -1 for a batch of
// its own such as a rigid part's volume batch or a batch made outside a Simulation), its index in
// that batch, its Model::solids index (-1 when the batch was made without one) and the kind.
struct ElementFailure {
  int32_t batch = -1;
  int32_t element = -1;
  int32_t solid = -1;
  ElementFailureKind kind = ElementFailureKind::NegativeVolume;
};

// A numerical failure during the run (an inverted element, NaN, dt below DTMIN): exit code 3.
class SolverError : public std::runtime_error {
 public:
  explicit SolverError(const std::string& what) : std::runtime_error(what) {}
  SolverError(const std::string& what, const ElementFailure& f) : std::runtime_error(what), failure_(f) {}
  // The solid element that failed, when the failure is one.
  const std::optional<ElementFailure>& element_failure() const { return failure_; }

 private:
  std::optional<ElementFailure> failure_;
};

// A model problem found when the solver is set up (e.g. an inverted element): exit code 2.
class SetupError : public std::runtime_error {
 public:
  explicit SetupError(const std::string& what) : std::runtime_error(what) {}
  SetupError(const std::string& what, const ElementFailure& f) : std::runtime_error(what), failure_(f) {}
  const std::optional<ElementFailure>& element_failure() const { return failure_; }

 private:
  std::optional<ElementFailure> failure_;
};

// An output that could not be written: the run ends with an error termination (exit code 4).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A solid batch that cannot be set up: an element's reference volume is zero or negative. The
// batch knows the element only by its index in SolidBatchInit::element order; the solver adds
// the batch and the model's element (SetupError with the ElementFailure).
class InvalidElementError : public std::invalid_argument {
 public:
  InvalidElementError(int32_t local, const std::string& what) : std::invalid_argument(what), local_(local) {}
  int32_t local_element() const { return local_; }
  ElementFailure failure() const { return {-1, local_, -1, ElementFailureKind::ReferenceVolume}; }

 private:
  int32_t local_;
};

// A precondition of the library's code that does not hold: a bug in neckdyn or in a caller of
// its API, never a problem of the input (input errors are located errors, above).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] inline void assert_failed(const char* file, int line, const char* condition, const std::string& message) {
  std::string what = std::string(file) + ":" + std::to_string(line) + ": internal error: " + condition;
  if (!message.empty()) what += ": " + message;
  throw InternalError(what);
}
}  // namespace detail

}  // namespace neckdyn

// Checks `condition` in every build type; when it does not hold, throws neckdyn::InternalError
// "FILE:LINE: internal error: CONDITION: MESSAGE". MESSAGE is a std::string expression, only
// formed when the check fails.
#define NECKDYN_ASSERT(condition, message)                                                        \
  do {                                                                                           \
    if (!(condition)) [[unlikely]]                                                               \
      ::neckdyn::detail::assert_failed(__FILE__, __LINE__, #condition, (message));               \
  } while (false)
