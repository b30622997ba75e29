// Penalty contact (docs/theory.md, "Contact"): the *CONTACT_ interfaces of a Model as one force
// provider. Each interface is one or two node-to-segment passes (slave nodes against master
// segments; surface-to-surface adds the reverse pass); the candidates of each slave node come
// from a bucket sort of the segments, re-run when the nodes have moved far enough; the forces
// (normal penalty, VDC damping, Coulomb friction with an elastic stick spring) are summed in a
// fixed order on one thread, so that the results are bitwise identical for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "neckdyn/loads/force_provider.hpp"
#include "neckdyn/model/model.hpp"

namespace neckdyn {

// A contact segment: a quadrilateral or triangle (n[3] == n[2]) of node indices, oriented with
// its normal pointing out of the solid behind it (shells: as the element's nodes give it).
struct ContactSegment {
  std::array<int32_t, 4> n{};
  bool shell = false;      // two-sided (a shell) or one-sided (a solid's face)
  double thickness = 0.0;  // shell thickness (0 for a solid's face)
  double stiffness = 0.0;  // SOFT = 0 penalty factor K A^2 / V (solid) or K A / max diagonal (shell)
  double depth = 0.0;      // thickness of the solid behind it (V / A), for the release depth
  int32_t part = -1;
};

// The segments that a contact side names: segment sets as given (oriented and given their
// stiffness from the element face they lie on), shells of parts, and the exterior faces of solid
// parts (faces that belong to one element of the part only). Throws SetupError for a segment
// that is on no element face, or a part without stiffness.
std::vector<ContactSegment> contact_segments(const Model& model, const ContactSide& side);

class ContactSet final : public ForceProvider {
 public:
  // X: reference coordinates (3 per node); rigid: 1 for the nodes on rigid bodies (empty: found
  // from the model's rigid parts, extra nodes and nodal rigid bodies). With IGNORE = 0,
  // initially penetrating slave nodes that are not on rigid bodies are moved back onto the
  // surface in X; every interface with initial penetrations gets a line in notes(). The nodal
  // masses (SOFT = 1, VDC) come with each force pass (ForceInput::mass).
  ContactSet(const Model& model, std::vector<double>& X, const std::vector<uint8_t>& rigid);
  ~ContactSet() override;
  ContactSet(ContactSet&&) noexcept;

  Route route() const override { return Route::Rows; }
  void compute(const ForceInput& in) override;
  StepLimit finish(const ForceInput& in) override;
  int64_t row_count() const override { return static_cast<int64_t>(row_node_.size()); }
  int32_t row_node(int64_t r) const override { return row_node_[r]; }
  const double* row(int64_t r) const override { return &f_[3 * r]; }

  struct Result {  // one interface: RCFORC and SLEOUT quantities of the last pass
    std::array<double, 3> slave_force{}, master_force{};
    double slave_energy = 0, master_energy = 0, friction_energy = 0;
    int64_t contacts = 0;  // slave nodes in contact
  };
  int size() const;
  int64_t slave_node_count() const;  // slave nodes of all passes (a node checked twice counts twice)
  Result result(int i) const;
  double energy() const;           // sliding energy, all interfaces (includes friction work)
  double friction_energy() const;  // friction dissipation, all interfaces
  // Initial penetrations found at t = 0 (one line per interface with any: count, worst depth,
  // where, what IGNORE did).
  const std::vector<std::string>& notes() const { return notes_; }
  // Search statistics: bucket sorts done, CPU seconds of the computing thread spent in the
  // search (with the motion check) and in the force computation.
  int64_t searches() const { return searches_; }
  double search_seconds() const { return search_s_; }
  double force_seconds() const { return force_s_; }

 private:
  struct Pass;
  struct Iface;
  struct Hit {
    int seg = -1;
    double pen = 0.0;
    std::array<double, 4> w{};
    std::array<double, 3> n{};
    int8_t side = 0;
  };
  void search(Pass& p, const double* x);
  Hit evaluate(const Iface& c, const Pass& p, size_t i, const double* x) const;
  void pass_forces(Iface& c, Pass& p, const ForceInput& in, bool active);
  void initial_penetrations(const Model& model, std::vector<double>& X, const std::vector<uint8_t>& rigid);

  std::vector<Iface> ifaces_;
  std::vector<int32_t> row_node_;
  std::vector<double> f_, f_prev_, x_prev_;  // 3 per row
  std::vector<int64_t> bucket_ptr_;          // bucket sort of the last search (cells, segments)
  std::vector<int32_t> bucket_;
  bool have_prev_ = false;
  double dt_soft_ = 0.0;  // the step that SOFT = 1 uses (the first step of the run)
  std::vector<std::string> notes_;
  int64_t searches_ = 0;
  double search_s_ = 0.0, force_s_ = 0.0;
};

}  // namespace neckdyn
