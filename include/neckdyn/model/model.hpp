// The Model: everything a deck says, as plain data with ids resolved to dense indices.
// Built by the deck reader (src/deck), consumed by the solver (src/solver). No behaviour here
// beyond small look-ups; every cross-reference is an index that the reader has checked.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

#include "neckdyn/model/source_loc.hpp"
#include "neckdyn/model/surfaces.hpp"
#include "neckdyn/model/preload.hpp"

namespace neckdyn {

// ---------------------------------------------------------------------------------------------
// Curves (*DEFINE_CURVE). Evaluation follows LS-DYNA: y(t) = SFO * f((t - OFFA) / SFA) + OFFO,
// linear interpolation, and beyond the first and last points linear extrapolation along the
// first and last segments (LS-DYNA does not hold the end values).
struct Curve {
  int64_t id = 0;
  std::string title;
  double sfa = 1.0, sfo = 1.0, offa = 0.0, offo = 0.0;
  int sidr = 0;  // 0 transient only, 1 preload phase only, 2 both (load curves; docs/keywords.md)
  std::vector<double> a, o;  // abscissae (strictly increasing) and ordinates, as given
  SourceLoc loc;
  double eval(double t) const;           // implemented in src/model/curve.cpp
  double derivative(double t) const;     // piecewise-constant slope dy/dt at t (end slopes outside)
};

// ---------------------------------------------------------------------------------------------
// Materials. Parameters are validated at read time; the solver converts them to kernel params.
struct MatElastic {  // *MAT_ELASTIC (MAT_001)
  double rho = 0, E = 0, pr = 0;
};

struct MatOgden {  // *MAT_OGDEN_RUBBER / *MAT_077_O, N = 0 (coefficients given)
  double rho = 0;
  double pr = 0;              // Poisson ratio (|PR| from the card)
  int nterms = 0;             // number of non-zero (mu, alpha) pairs, <= 8
  std::array<double, 8> mu{}, alpha{};
  int nprony = 0;             // Prony terms (GI, BETAI rows), <= 6
  std::array<double, 6> gi{}, betai{};
  double shear_modulus() const;  // G0 = 1/2 sum mu_i alpha_i
  double bulk_modulus() const;   // K = 2 G0 (1 + PR) / (3 (1 - 2 PR))
};

struct MatQlv {  // *MAT_QUASILINEAR_VISCOELASTIC (MAT_176), coefficients given (LC1 = LC2 = 0)
  double rho = 0, K = 0;
  int nterms = 0;                  // non-zero (G, BETA) pairs, packed, <= 12
  std::array<double, 12> g{}, beta{};
  std::array<double, 6> c{};       // C1 .. C6 of the instantaneous elastic response
  int form = 0;                    // FORM 0 or 1
};

struct MatNull {  // *MAT_NULL (MAT_009) on shells: contact skins without stiffness
  double rho = 0;
  double ym = 0, pr = 0;  // YM, PR: used for the contact stiffness only (as in LS-DYNA)
};

struct MatRigid {  // *MAT_RIGID (MAT_020): a part of a rigid body
  double rho = 0, E = 0, pr = 0;
  double cmo = 0;
  int con1 = 0, con2 = 0;
};

// Discrete-element materials (*MAT_S01 ... *MAT_S15). A curve field holds an index into
// Model::curves, -1 when the card gives a constant instead (see each field).
struct MatSpringElastic {  // *MAT_SPRING_ELASTIC (S01)
  double rho = 0;          // unused (discrete materials have no density); kept for density()
  double k = 0;
};
struct MatDamperViscous {  // *MAT_DAMPER_VISCOUS (S02)
  double rho = 0;
  double dc = 0;
};
struct MatSpringElastoplastic {  // *MAT_SPRING_ELASTOPLASTIC (S03)
  double rho = 0;
  double k = 0, kt = 0, fy = 0;
};
struct MatSpringNonlinearElastic {  // *MAT_SPRING_NONLINEAR_ELASTIC (S04)
  double rho = 0;
  int lcd = -1;  // force vs deflection (required)
  int lcr = -1;  // scale factor vs rate, -1: none
};
struct MatDamperNonlinearViscous {  // *MAT_DAMPER_NONLINEAR_VISCOUS (S05)
  double rho = 0;
  int lcdr = -1;  // force vs rate (required)
};
struct MatSpringMuscle {  // *MAT_SPRING_MUSCLE (S15); LS-DYNA field semantics
  double rho = 0;
  double l0 = 0, vmax = 0;
  double sv = 1.0;   int sv_curve = -1;   // SV < 0: curve |SV|; otherwise the constant 1
  double a = 0;      int a_curve = -1;    // A < 0: curve |A| of time; A > 0: constant
  double fmax = 0;
  int tl_curve = -1;                      // TL < 0: curve; TL > 0: 1.0
  int tv_curve = -1;                      // TV < 0: curve; TV > 0: 1.0
  double fpe = 0;    int fpe_curve = -1;  // FPE < 0: curve; 0: exponential; > 0: none
  double lmax = 0, ksh = 0;
};

// *MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM (MAT_119), elastic-nonlinear only (IUNLD = 0: loading
// and unloading follow the loading curve). DOF order r, s, t (translations), then r, s, t
// (rotations about the local axes). Curve fields hold an index into Model::curves, -1 when the
// card gives 0 (no force / moment from that curve for that DOF).
struct Mat119 {
  double rho = 0;
  double kt = 0, kr = 0;          // KT, KR as given (unused with IUNLD = 0; kept for output)
  std::array<int, 6> load{-1, -1, -1, -1, -1, -1};     // LCIDTR LCIDTS LCIDTT LCIDRR LCIDRS LCIDRT
  std::array<int, 6> damping{-1, -1, -1, -1, -1, -1};  // LCIDTDR ... LCIDRDT: force vs rate
};

using MaterialData = std::variant<MatElastic, MatOgden, MatRigid, MatSpringElastic, MatDamperViscous,
                                  MatSpringElastoplastic, MatSpringNonlinearElastic,
                                  MatDamperNonlinearViscous, MatSpringMuscle, Mat119, MatQlv, MatNull>;

struct Material {
  int64_t id = 0;
  std::string keyword;  // e.g. "*MAT_OGDEN_RUBBER"
  MaterialData data;
  SourceLoc loc;
  double density() const;
};

// ---------------------------------------------------------------------------------------------
struct SectionSolid {  // *SECTION_SOLID
  int64_t id = 0;
  int elform = 1;  // 1: one-point + hourglass control; 2: selective reduced (see docs/theory.md)
  SourceLoc loc;
};

struct SectionDiscrete {  // *SECTION_DISCRETE
  int64_t id = 0;
  int dro = 0;             // 0 translational (the only one supported)
  double kd = 0, v0 = 0, cl = 0, fd = 0;
  double cdl = 0, tdl = 0;  // deflection limits in compression / tension (0: none)
  SourceLoc loc;
};

struct SectionBeam {  // *SECTION_BEAM, ELFORM 6 (discrete beam) only
  int64_t id = 0;
  int elform = 6;
  int cst = 0;
  // SCOOR: where the element triad is carried: -1 body of node 1, 0 the mid rotation of the two
  // bodies (default), +1 body of node 2 (the other LS-DYNA values are rejected).
  double scoor = 0.0;
  double vol = 0.0, iner = 0.0;  // VOL, INER (lumped volume / inertia; 0 when blank)
  int cid = -1;                  // CID: index into Model::coordinate_systems, -1 when 0
  SourceLoc loc;
};

// *DEFINE_COORDINATE_NODES / *DEFINE_COORDINATE_SYSTEM: a right-handed orthonormal system fixed
// at its reference position. axes[j] is the j-th unit axis (x, y, z) in global components.
struct CoordinateSystem {
  int64_t id = 0;
  std::string keyword;
  std::array<double, 3> origin{};
  std::array<std::array<double, 3>, 3> axes{};
  SourceLoc loc;
};

struct Hourglass {  // *HOURGLASS (or defaults from *CONTROL_HOURGLASS)
  int64_t id = 0;
  int ihq = 0;       // 0 -> default (1). 1-3: viscous forms; 4-6: stiffness forms
  double qm = 0.1;   // hourglass coefficient
  double q1 = 1.5, q2 = 0.06;  // part-level bulk viscosity (quadratic, linear)
  SourceLoc loc;
};

struct Part {
  int64_t id = 0;
  std::string heading;
  int section = -1;    // index into Model::sections (solid parts) ...
  int section_discrete = -1;  // ... or into Model::discrete_sections (discrete parts)
  int section_beam = -1;      // ... or into Model::beam_sections (discrete-beam parts)
  int section_shell = -1;     // ... or into Model::shell_sections (rigid or null shell parts)
  int material = -1;   // index into Model::materials
  int hourglass = -1;  // index into Model::hourglasses, -1: control defaults
  SourceLoc loc;
};

// ---------------------------------------------------------------------------------------------
enum class SolidShape : uint8_t { Hex8, Wedge6 };

struct SolidElement {
  int64_t id = 0;
  int part = -1;                 // index into Model::parts
  SolidShape shape = SolidShape::Hex8;
  // Node indices into Model::nodes. Hex8: LS-DYNA order N1..N8. Wedge6: the six distinct
  // nodes of the degenerate form N1 N2 N3 N4 N5 N5 N6 N6, stored as {N1,N2,N5, N4,N3,N6}
  // (triangle 1 = N1 N2 N5, triangle 2 = N4 N3 N6, so node k of the first triangle is joined
  // to node k of the second); entries 6 and 7 are -1.
  std::array<int32_t, 8> nodes{};
  SourceLoc loc;
};

struct DiscreteElement {  // *ELEMENT_DISCRETE
  int64_t id = 0;
  int part = -1;
  int32_t n1 = -1, n2 = -1;  // node indices
  int vid = 0;               // orientation vector (0: along the element); only 0 supported
  double s = 1.0;            // scale factor on force
  int pf = 0;
  double offset = 0.0;       // initial offset, added to the deflection: dl = l - l0 + OFFSET
  SourceLoc loc;
};

struct BeamElement {  // *ELEMENT_BEAM in a part with a *SECTION_BEAM ELFORM 6 (6-DOF joint)
  int64_t id = 0;
  int part = -1;
  int32_t n1 = -1, n2 = -1;
  int32_t n3 = -1;  // orientation node, -1 when N3 = 0
  // Reference local axes r, s, t (unit vectors, global components), set by the reader: the
  // section's CID if given (r, s, t = its x, y, z); else from N3 (r along N1->N2, N3 in the r-s
  // plane); else r along N1->N2 and s from the global axis least aligned with r (see
  // docs/keywords.md, *ELEMENT_BEAM).
  std::array<std::array<double, 3>, 3> axes0{};
  SourceLoc loc;
};

struct PointMass {  // *ELEMENT_MASS
  int64_t id = 0;
  int32_t node = -1;
  double mass = 0;
  int part = -1;  // -1 when PID is blank/0
  SourceLoc loc;
};

struct NodeSet {
  int64_t id = 0;
  std::vector<int32_t> nodes;  // node indices
  SourceLoc loc;
};

struct PartSet {
  int64_t id = 0;
  std::vector<int32_t> parts;  // part indices
  SourceLoc loc;
};

// ---------------------------------------------------------------------------------------------
// Boundary conditions and loads, expanded to nodes by the reader.
struct Spc {  // *BOUNDARY_SPC_NODE / _SET: translational dofs only matter for solids
  int32_t node = -1;
  bool dof[3] = {false, false, false};  // DOFX, DOFY, DOFZ
};

struct PrescribedMotionNode {  // *BOUNDARY_PRESCRIBED_MOTION_NODE / _SET
  int32_t node = -1;
  int dof = 1;        // 1,2,3 = x,y,z (LS-DYNA 4 (=all three along VID) not supported)
  int vad = 0;        // 0 velocity, 1 acceleration, 2 displacement
  int curve = -1;     // index into Model::curves
  double sf = 1.0;
  double birth = 0.0, death = 1e28;
  SourceLoc loc;
};

struct InitialVelocity {  // *INITIAL_VELOCITY(_NODE), expanded per node
  int32_t node = -1;
  double v[3] = {0, 0, 0};
};

// ---------------------------------------------------------------------------------------------
// Rigid bodies. A rigid body is a *MAT_RIGID part (its elements give its mass unless
// *PART_INERTIA says), or a *CONSTRAINED_NODAL_RIGID_BODY node set.
struct PartInertia {  // *PART_INERTIA: given mass properties of a rigid part
  int part = -1;
  double xc = 0, yc = 0, zc = 0, tm = 0;
  int ircs = 0;
  int32_t node = -1;  // NODEID: its coordinates are the centre, -1 if none
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;  // tensor components
  double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};  // initial translational / rotational velocity
  SourceLoc loc;
};

struct RigidMerge {  // *CONSTRAINED_RIGID_BODIES
  int lead = -1, constrained = -1;  // part indices
  int iflag = 0;
  SourceLoc loc;
};

struct ExtraNodes {  // *CONSTRAINED_EXTRA_NODES_NODE / _SET
  int part = -1;  // rigid part index
  std::vector<int32_t> nodes;
  int iflag = 0;
  SourceLoc loc;
};

struct NodalRigidBody {  // *CONSTRAINED_NODAL_RIGID_BODY
  int64_t id = 0;  // its PID (an id of its own, need not be a *PART)
  std::vector<int32_t> nodes;
  int32_t pnode = -1;
  SourceLoc loc;
};

struct PrescribedMotionRigid {  // *BOUNDARY_PRESCRIBED_MOTION_RIGID
  int part = -1;   // rigid part index (or a nodal rigid body: see rigid_id)
  int64_t rigid_id = 0;  // the PID as given (a *PART id or a nodal rigid body's id)
  int dof = 1;     // 1-3 translation x,y,z; 5-7 rotation about x,y,z (global)
  int vad = 0;     // 0 velocity, 1 acceleration, 2 displacement
  int curve = -1;
  double sf = 1.0;
  double birth = 0.0, death = 1e28;
  SourceLoc loc;
};

struct InitialVelocityRigid {  // *INITIAL_VELOCITY_RIGID_BODY
  int64_t rigid_id = 0;
  double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  SourceLoc loc;
};

struct BodyLoad {  // *LOAD_BODY_X/Y/Z: acceleration a(t) = SF * curve(t) along +axis; the
  int axis = 0;    // force on each node is -m a (LS-DYNA convention: gravity is +9.81 in Z)
  int curve = -1;
  double sf = 1.0;
  SourceLoc loc;
};

// ---------------------------------------------------------------------------------------------
struct ControlTermination {
  double endtim = 0.0;
  int64_t endcyc = 0;
  double dtmin = 0.0;  // factor on the initial step
  bool given = false;
  SourceLoc loc;
};

struct ControlTimestep {
  double dtinit = 0.0;
  double tssfac = 0.9;
  double dt2ms = 0.0;  // < 0: selective mass scaling to TSSFAC*|DT2MS|
  SourceLoc loc;       // of the *CONTROL_TIMESTEP card; empty file when the deck has none
};

struct BulkViscosity {
  double q1 = 1.5;   // quadratic coefficient
  double q2 = 0.06;  // linear coefficient
};

// Output requests. dt <= 0 means "not requested".
struct DatabaseRequest {
  double dt = 0.0;
  bool given = false;
};

struct OutputRequests {
  DatabaseRequest glstat, matsum, nodout, elout, d3plot, rbdout, deforc;
  DatabaseRequest rcforc, sleout;  // contact resultants and energies (*DATABASE_RCFORC, _SLEOUT)
  int d3plot_beam = 0;  // *DATABASE_BINARY_D3PLOT BEAM: 1 leaves the discrete elements out of d3plot
  std::vector<int32_t> history_nodes;     // node indices (*DATABASE_HISTORY_NODE(_SET))
  std::vector<int32_t> history_solids;    // solid element indices (*DATABASE_HISTORY_SOLID)
  std::vector<int32_t> history_discretes; // discrete element indices (*DATABASE_HISTORY_DISCRETE)
};

struct Parameter {
  char type = 'R';  // R, I or C
  std::string name;
  std::string value;  // as text; R/I also hold the number in `number`
  double number = 0.0;
  bool overridden = false;  // set by --set NAME=VALUE
};

// ---------------------------------------------------------------------------------------------
// Neck-model information from the deck's directive comments ($NECKDYN lines, docs/keywords.md,
// "neckdyn directives"): which rigid bodies are the head and T1, the occipital-condyle joint,
// and which solid parts make up each muscle. Indices are checked by the reader.
struct NeckMuscle {  // $NECKDYN MUSCLE <pid> <name> <side>
  int part = -1;     // index into Model::parts (a deformable solid part)
  std::string name;  // as written, e.g. "sternocleidomastoid"
  char side = 'L';   // 'L' or 'R'
  SourceLoc loc;
};

struct NeckSegment {  // $NECKDYN SEGMENT <name> <lower pid> <upper pid>: one intervertebral level
  std::string name;    // as written, e.g. "C2-C3"
  int lower_part = -1; // index into Model::parts (a *MAT_RIGID part), the caudal body
  int upper_part = -1; // the cranial body
  SourceLoc loc;
};

struct NeckInfo {
  int head_part = -1;           // $NECKDYN HEAD: index into Model::parts (a *MAT_RIGID part), -1: none
  int t1_part = -1;             // $NECKDYN T1: index into Model::parts (a *MAT_RIGID part), -1: none
  int32_t t1_origin_node = -1;  // $NECKDYN T1_ORIGIN: node index (on the T1 body); -1: T1's centre of mass
  int occ_joint = -1;           // $NECKDYN OCC_JOINT: index into Model::beams, -1: none
  double kinematics_dt = 0.001; // $NECKDYN KINEMATICS_DT: interval of kinematics.csv
  std::vector<NeckMuscle> muscles;
  std::vector<NeckSegment> segments;  // segments.csv, in directive order
  std::string corridors;        // $NECKDYN CORRIDORS: the case's corridor file for report.html, "" if none
  SourceLoc head_loc, t1_loc;
  bool has_kinematics() const { return head_part >= 0 && t1_part >= 0; }
};

// ---------------------------------------------------------------------------------------------
struct Model {
  std::string title;
  std::string deck_path;

  std::vector<int64_t> node_ids;
  std::vector<std::array<double, 3>> node_x;  // reference coordinates
  std::unordered_map<int64_t, int32_t> node_index;

  std::vector<Part> parts;
  std::vector<SectionSolid> sections;
  std::vector<Material> materials;
  std::vector<Hourglass> hourglasses;
  std::vector<Curve> curves;
  std::vector<NodeSet> node_sets;
  std::vector<PartSet> part_sets;
  std::vector<SolidElement> solids;
  std::vector<SectionDiscrete> discrete_sections;
  std::vector<DiscreteElement> discretes;
  std::vector<SectionBeam> beam_sections;
  std::vector<BeamElement> beams;
  std::vector<CoordinateSystem> coordinate_systems;
  std::vector<PointMass> point_masses;
  std::vector<PartInertia> part_inertias;
  std::vector<RigidMerge> rigid_merges;
  std::vector<ExtraNodes> extra_nodes;
  std::vector<NodalRigidBody> nodal_rigid_bodies;
  std::vector<PrescribedMotionRigid> prescribed_rigid;
  std::vector<InitialVelocityRigid> initial_velocities_rigid;
  std::vector<SectionShell> shell_sections;  // shells, segment sets, contacts: surfaces.hpp
  std::vector<ShellElement> shells;
  std::vector<SegmentSet> segment_sets;
  std::vector<ContactInterface> contacts;

  std::vector<Spc> spcs;
  std::vector<PrescribedMotionNode> prescribed;
  std::vector<InitialVelocity> initial_velocities;
  std::vector<BodyLoad> body_loads;

  ControlTermination termination;
  ControlTimestep timestep;
  ControlDynamicRelaxation dynamic_relaxation;  // the preload phase (src/implicit)
  ControlImplicit implicit;                     // its implicit static solve
  Hourglass hourglass_default;  // from *CONTROL_HOURGLASS (IHQ, QH)
  BulkViscosity bulk_viscosity;
  OutputRequests outputs;

  std::vector<Parameter> parameters;  // parameters in force, in order of definition
  NeckInfo neck;                      // $NECKDYN directives

  int find_part(int64_t id) const;  // -1 if absent (linear search is fine: parts are few)
};

}  // namespace neckdyn
