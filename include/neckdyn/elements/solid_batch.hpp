// Solid element batches: one (formulation, material) pair, struct-of-arrays storage, one kernel
// loop per cycle. Total Lagrangian: F = sum_a x_a (x) B0_a with reference shape-function
// gradients precomputed; nodal forces f_a = -sum_points w V0 (F S) B0_a (+ hourglass, bulk
// viscosity). Element forces are summed, in element order, into the node-force rows of their
// force group (a fixed run of consecutive elements and the nodes they touch); the solver sums
// the rows of each node in a fixed order, so results do not depend on the thread count.
// Equations: docs/theory.md, "Elements"; the force groups: docs/theory.md, "The cycle".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "neckdyn/errors.hpp"
#include "neckdyn/materials/solid_material.hpp"

namespace neckdyn {

// Allocator of 64-byte aligned storage (a cache line): the one-point hexa loads its lane-major
// arrays as whole 32-byte vectors, which must not straddle cache lines (a large std::vector
// from malloc starts 16 bytes past a page boundary).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const { return false; }
};
template <class T>
using AlignedVector = std::vector<T, CacheLineAllocator<T>>;

enum class SolidFormulation : uint8_t {
  Hex1Point,             // ELFORM 1: one point (mean gradient) + hourglass control
  HexSelectiveReduced,   // ELFORM 2: isochoric + viscous at 2x2x2 points, volumetric at 1 point
  WedgeSelectiveReduced  // 6-node wedge: isochoric + viscous at 6 points, volumetric at 1 point
};

struct HourglassControl {
  int ihq = 1;      // 1-3: viscous (Flanagan-Belytschko projection); 4-6: stiffness form
  double qm = 0.1;
};

struct BulkViscosityParams {
  double q1 = 1.5;   // quadratic
  double q2 = 0.06;  // linear
};

struct SolidBatchInit {
  SolidFormulation form = SolidFormulation::Hex1Point;
  SolidMaterial mat;  // its whole point response (solid_material.hpp)
  HourglassControl hg;
  BulkViscosityParams bv;
  std::vector<int32_t> element;                // index of each element in Model::solids
  std::vector<std::array<int32_t, 8>> conn;    // node indices; wedges use the first 6
  // Also keep each element's own nodal forces (element_forces()), for tests and checks; the
  // solver does not need them (it reads the force groups' node rows).
  bool keep_element_forces = false;
};

// Result of one force pass.
struct SolidPassResult {
  double dt_min = 1e300;  // smallest element stable step (without TSSFAC) in this batch
  int32_t dt_elem = -1;   // batch-local element giving it
  int32_t failed = -1;    // batch-local element with J <= 0 or a non-finite stress, else -1
  bool failed_nan = false;  // true: non-finite; false: negative/zero Jacobian
};

class SolidBatch {
 public:
  // X: reference coordinates of all nodes, 3 doubles per node (the solver's node order).
  SolidBatch(const SolidBatchInit& init, const double* X);

  SolidFormulation formulation() const { return form_; }
  int size() const { return static_cast<int>(element_.size()); }
  int nodes_per_element() const { return npe_; }
  int32_t model_element(int e) const { return element_[e]; }
  const int32_t* nodes(int e) const { return &conn_[static_cast<size_t>(e) * npe_]; }

  // Lumped nodal mass of element e (rho V0 / npe per node).
  double node_mass(int e) const;
  double reference_volume(int e) const { return V0_[e]; }

  // Mass scaling: element e's nodal masses are multiplied by `factor` (>= 1) by the solver; its
  // stable step then grows by sqrt(factor). Forces and energies use the physical density.
  void set_mass_scale(int e, double factor);
  double mass_scale(int e) const { return dt_scale_.empty() ? 1.0 : dt_scale_[e] * dt_scale_[e]; }
  // Stable step of element e at the last compute(), without TSSFAC and without mass scaling.
  double element_step(int e) const { return dt_[e]; }

  // Stable step of each element at positions x, without TSSFAC (for checks and mass scaling).
  void element_steps(const double* x, std::vector<double>& dt_out) const;

  // Forces on the nodes from the elements at positions x (3 per node) and half-step velocities
  // v, advancing material history over dt (the step that led to x). Writes the node-force
  // rows and the per-element results below. Threads: OpenMP over the force groups inside;
  // deterministic.
  SolidPassResult compute(const double* x, const double* v, double dt);

  // The same pass in pieces, for one parallel loop over the units of all batches (the solver's
  // neck models have dozens of parts of a few hundred elements each): begin_pass(dt), then
  // compute_unit(u) for every u < work_units() in any order and on any thread, then end_pass()
  // (serial reductions). A unit is one force group: kGroupElements consecutive elements (fewer
  // at the end of the batch), computed in blocks of kPointLanes, whose forces are summed into
  // the group's own node rows in element order. No two units write the same memory, and an
  // element's numbers do not depend on which thread computes its unit.
  int work_units() const;
  void begin_pass(double dt);
  void compute_unit(const double* x, const double* v, double dt, int u);
  SolidPassResult end_pass();

  static constexpr int kGroupElements = 128;  // elements per force group (16 blocks of 8)

  // Node-force rows of the last compute(): row r holds the summed forces (3 doubles) of the
  // elements of one force group acting ON node force_row_node(r). Rows are in group order;
  // a node touched by k groups has k rows. A failed element contributes nothing.
  int force_rows() const { return static_cast<int>(row_node_.size()); }
  int32_t force_row_node(int r) const { return row_node_[r]; }
  const double* force_row(int r) const { return &row_f_[3 * static_cast<size_t>(r)]; }
  // Adds every row to f (3 doubles per node), in row order.
  void add_node_forces(double* f) const;

  // Element nodal forces of the last compute(), [e][a][3], the force acting ON node a; only
  // with SolidBatchInit::keep_element_forces (else empty). Zero for a failed element.
  const double* element_forces() const { return force_.data(); }

  // Per-element results of the last compute().
  double internal_energy(int e) const { return eint_[e]; }    // total internal work (J)
  double hourglass_energy(int e) const { return ehg_[e]; }
  double max_principal_log_strain(int e) const { return strain_[e]; }  // current
  // Cauchy stress (volume average) of the last compute(); x must be the positions that pass
  // used (the one-point hexa forms it from them and its PK2; zero for a failed element).
  Sym6 cauchy_stress(int e, const double* x) const;

 private:
  SolidFormulation form_;
  SolidMaterial mat_;  // with its per-pass factors (begin_pass)
  HourglassControl hg_;
  BulkViscosityParams bv_;
  int npe_ = 8;   // nodes per element
  int npt_ = 1;   // integration points per element (isochoric part; 1 for Hex1Point)
  std::vector<int32_t> element_;
  std::vector<int32_t> conn_;      // [e][npe] (wedges possibly reordered to positive volume)
  AlignedVector<double> V0_;       // reference volume
  std::vector<double> B0_;         // [e][pt][npe][3] reference gradients (selective forms only)
  std::vector<double> w_;          // [e][pt] weight * reference Jacobian (selective forms only)
  // mean (one-point) reference gradients: selective forms [e][npe][3]; the one-point hexa
  // lane-major [block][8][3][lane] (mean_gradients() gives an element's)
  AlignedVector<double> Bc_;
  AlignedVector<double> hX_;       // Hex1Point only: h_alpha . X [block][4][3][lane]: gamma from Bc_
  AlignedVector<double> hgk_;      // [e] stiffness k (IHQ 4-6) or QM rho V0^(2/3)/4 (IHQ 1-3)
  // material history (history_size() doubles per point): selective forms [e][pt][k]; the
  // one-point hexa lane-major per block of kPointLanes elements, [block][k][lane] (no transposes)
  AlignedVector<double> hist_;
  std::vector<Sym6> S_prev_;       // selective forms: [e][pt] PK2 of the last pass, for energy
  std::vector<Sym6> E_prev_;       // selective forms: [e][pt] Green strain of the last pass
  AlignedVector<double> S1_, E1_;  // one-point hexa: the same, [block][6][lane]
  std::vector<Sym6> Sm_prev_;      // [e] selective forms: volumetric + bulk-viscous PK2, mean pt
  std::vector<Sym6> Em_prev_;      // [e] selective forms: Green strain at the mean point
  std::vector<double> force_;      // [e][npe][3] element forces, only if keep_element_forces
  std::vector<int32_t> group_row0_;  // [group + 1] first row of each force group
  std::vector<uint16_t> row_count_;  // [row] corners summed into the row
  std::vector<uint16_t> corner_off_; // [group][row][corner] offset of the corner's force in
                                     // the unit's buffer, element order within a row
  std::vector<int32_t> row_node_;  // [row] node of each node-force row
  std::vector<double> row_f_;      // [row][3] summed element forces of the group on the node
  AlignedVector<double> eint_, ehg_, strain_;  // [e], loaded 4 at a time by the one-point hexa
  AlignedVector<double> dt_;       // [e] stable step of the last compute()
  std::vector<double> point_ratio_; // [e] max point / mean sum_a |B0_a|^2 (selective forms only)
  std::vector<double> dt_scale_;   // [e] sqrt(mass-scaling factor); empty: no scaling
  std::vector<uint8_t> fail_;      // [e] 0 ok, 1 J <= 0, 2 non-finite
  std::vector<Sym6> sigma_;        // [e] Cauchy stress (volume average; selective forms only)

  std::vector<SolidPassResult> unit_result_;  // [unit] its part of the pass reductions

  // One block of kPointLanes elements; their nodal forces to fout ([e - first][npe][3]).
  // Element e's mean reference gradients [a][3] (either layout).
  void mean_gradients(int e, double* B) const;
  // Templates on the material type (the alternatives of SolidMaterial).
  template <class Mat>
  void compute_hex1_block(const Mat& mat, const double* x, const double* v, double dt, int blk,
                          double* fout);
  template <class Mat>
  void compute_selective_block(const Mat& mat, const double* x, const double* v, double dt,
                               int blk, double* fout);
  int history_size() const;  // the material's, per integration point

 public:
  // Bytes this batch holds per element (all per-element arrays; for docs/performance.md).
  double bytes_per_element() const;
};

}  // namespace neckdyn
