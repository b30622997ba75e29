// Verification helpers: closed-form reference solutions written independently of the library
// (no call into src/materials), a small structured-mesh + keyword-deck writer, and run helpers.
//
// Reference material law (the project's documented equations, re-derived here):
//   W = sum_j mu_j/alpha_j sum_i (lbar_i^alpha_j - 1) + K/2 (J-1)^2,  lbar_i = J^(-1/3) l_i
//   principal Kirchhoff stress  tau_i = l_i dW/dl_i
//                               = sum_j mu_j (lbar_i^a_j - 1/3 sum_k lbar_k^a_j) + J K (J-1)
//   Cauchy sigma_i = tau_i / J, G0 = 1/2 sum mu a, K = 2 G0 (1+nu) / (3 (1-2 nu)).
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace ver {

// ------------------------------------------------------------------------------------------
// Material reference
struct MatRef {
  std::vector<double> mu, alpha;
  double pr = 0.4999;
  double rho = 1060.0;
  std::vector<double> G, beta;  // Prony shear moduli and decay rates
  double G0() const {
    double g = 0;
    for (size_t j = 0; j < mu.size(); ++j) g += 0.5 * mu[j] * alpha[j];
    return g;
  }
  double K() const { return 2.0 * G0() * (1.0 + pr) / (3.0 * (1.0 - 2.0 * pr)); }
  double c_dil() const { return std::sqrt((K() + 4.0 / 3.0 * G0()) / rho); }
};

inline MatRef muscle(double pr) { return MatRef{{28643.0, 172000.0}, {12.0, 0.5}, pr, 1060.0, {}, {}}; }
// *MAT_ELASTIC as documented: neo-Hooke mu = G = E/(2(1+nu)), alpha = 2, K = E/(3(1-2nu)).
inline MatRef elastic(double E, double nu, double rho) {
  return MatRef{{E / (2.0 * (1.0 + nu))}, {2.0}, nu, rho, {}, {}};
}

// Principal Kirchhoff stresses for principal stretches l.
inline std::array<double, 3> kirchhoff(const MatRef& m, const std::array<double, 3>& l) {
  const double J = l[0] * l[1] * l[2];
  const double c = std::cbrt(J);
  const double lb[3] = {l[0] / c, l[1] / c, l[2] / c};
  std::array<double, 3> t{};
  const double p = J * m.K() * (J - 1.0);
  for (int i = 0; i < 3; ++i) t[i] = p;
  for (size_t j = 0; j < m.mu.size(); ++j) {
    double pw[3], s = 0;
    for (int k = 0; k < 3; ++k) s += (pw[k] = std::pow(lb[k], m.alpha[j]));
    for (int i = 0; i < 3; ++i) t[i] += m.mu[j] * (pw[i] - s / 3.0);
  }
  return t;
}

inline double energy_density(const MatRef& m, const std::array<double, 3>& l) {
  const double J = l[0] * l[1] * l[2];
  const double c = std::cbrt(J);
  double W = 0.5 * m.K() * (J - 1.0) * (J - 1.0);
  for (size_t j = 0; j < m.mu.size(); ++j)
    for (int k = 0; k < 3; ++k) W += m.mu[j] / m.alpha[j] * (std::pow(l[k] / c, m.alpha[j]) - 1.0);
  return W;
}

// Cauchy stress for a deformation gradient F (spectral form on b = F F^T).
inline Eigen::Matrix3d cauchy(const MatRef& m, const Eigen::Matrix3d& F) {
  const Eigen::Matrix3d b = F * F.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double J = F.determinant();
  // Principal stretches from eigenvalues, rescaled so that their product is exactly det F.
  std::array<double, 3> l = {std::sqrt(ev(0)), std::sqrt(ev(1)), std::sqrt(ev(2))};
  const double sc = std::cbrt(J / (l[0] * l[1] * l[2]));
  for (double& v : l) v *= sc;
  const auto t = kirchhoff(m, l);
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) s += (t[i] / J) * es.eigenvectors().col(i) * es.eigenvectors().col(i).transpose();
  return s;
}

// Uniaxial tension, incompressible: nominal stress P(l) = sum mu (l^(a-1) - l^(-a/2-1)).
inline double nominal_incompressible(const MatRef& m, double l) {
  double P = 0;
  for (size_t j = 0; j < m.mu.size(); ++j)
    P += m.mu[j] * (std::pow(l, m.alpha[j] - 1.0) - std::pow(l, -m.alpha[j] / 2.0 - 1.0));
  return P;
}
inline double energy_incompressible(const MatRef& m, double l) {
  double W = 0;
  for (size_t j = 0; j < m.mu.size(); ++j)
    W += m.mu[j] / m.alpha[j] * (std::pow(l, m.alpha[j]) + 2.0 * std::pow(l, -m.alpha[j] / 2.0) - 3.0);
  return W;
}

// Uniaxial tension, compressible: lateral stretch with zero lateral stress (bisection).
inline double lateral_stretch(const MatRef& m, double l) {
  double a = 0.3, b = 1.5;
  for (int it = 0; it < 200; ++it) {
    const double c = 0.5 * (a + b);
    const auto t = kirchhoff(m, {l, c, c});
    (t[1] > 0 ? b : a) = c;
  }
  return 0.5 * (a + b);
}
inline double cauchy_uniaxial(const MatRef& m, double l) {
  const double q = lateral_stretch(m, l);
  return kirchhoff(m, {l, q, q})[0] / (l * q * q);
}
inline double nominal_compressible(const MatRef& m, double l) {
  const double q = lateral_stretch(m, l);
  return cauchy_uniaxial(m, l) * q * q;
}

inline Eigen::Matrix3d voigt_to_mat(const neckdyn::Sym6& s) {
  Eigen::Matrix3d M;
  M << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
  return M;
}

// Quintic smoothstep (C2 at both ends) and its integral.
inline double smooth5(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}
inline double smooth5_int(double x) {  // int_0^x smooth5
  if (x <= 0) return 0;
  if (x >= 1) return 0.5 + (x - 1.0);
  return x * x * x * x * (2.5 - 3.0 * x + x * x);
}

// ------------------------------------------------------------------------------------------
// Structured block mesh. Node (i,j,k) has id 1 + i + (nx+1)(j + (ny+1)k).
struct Elem {
  int64_t id;
  int pid;
  std::array<int64_t, 8> n;  // deck node ids (wedges: N1 N2 N3 N4 N5 N5 N6 N6)
  int cell;
};
struct Mesh {
  int nx = 0, ny = 0, nz = 0;
  double lx = 0, ly = 0, lz = 0;
  std::vector<std::array<double, 3>> X;  // by id-1
  std::vector<Elem> elems;
  std::vector<std::array<int64_t, 8>> cell_corners;  // per cell, hex order
  int64_t nid(int i, int j, int k) const { return 1 + i + (nx + 1) * (j + (ny + 1) * k); }
  std::array<int, 3> ijk(int64_t id) const {
    const int64_t q = id - 1;
    return {static_cast<int>(q % (nx + 1)), static_cast<int>((q / (nx + 1)) % (ny + 1)),
            static_cast<int>(q / ((nx + 1) * (ny + 1)))};
  }
  std::vector<int64_t> nodes_where(const std::function<bool(int, int, int)>& f) const {
    std::vector<int64_t> out;
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
          if (f(i, j, k)) out.push_back(nid(i, j, k));
    return out;
  }
};

// kind(i,j,k) -> {pid, wedge?}
inline Mesh block(int nx, int ny, int nz, double lx, double ly, double lz,
                  const std::function<std::pair<int, bool>(int, int, int)>& kind) {
  Mesh m;
  m.nx = nx; m.ny = ny; m.nz = nz; m.lx = lx; m.ly = ly; m.lz = lz;
  m.X.resize(static_cast<size_t>((nx + 1) * (ny + 1) * (nz + 1)));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.X[m.nid(i, j, k) - 1] = {lx * i / nx, ly * j / ny, lz * k / nz};
  int64_t eid = 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto p = [&](int a, int b, int c) { return m.nid(i + a, j + b, k + c); };
        const int cell = static_cast<int>(m.cell_corners.size());
        m.cell_corners.push_back({p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0), p(0, 0, 1), p(1, 0, 1),
                                  p(1, 1, 1), p(0, 1, 1)});
        const auto [pid, wedge] = kind(i, j, k);
        if (!wedge) {
          m.elems.push_back({eid++, pid, m.cell_corners.back(), cell});
        } else {
          // Split along the plane through p000 p101 p010 p111; prism axes along y.
          m.elems.push_back({eid++, pid, {p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0), p(1, 0, 1), p(1, 0, 1),
                                          p(1, 1, 1), p(1, 1, 1)}, cell});
          m.elems.push_back({eid++, pid, {p(0, 1, 0), p(0, 1, 1), p(0, 0, 1), p(0, 0, 0), p(1, 1, 1), p(1, 1, 1),
                                          p(1, 0, 1), p(1, 0, 1)}, cell});
        }
      }
  return m;
}

// ------------------------------------------------------------------------------------------
// Deck text
inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

struct Deck {
  std::ostringstream s;
  Deck() { s << "*KEYWORD\n*TITLE\nverification\n"; }
  void line(const std::string& t) { s << t << "\n"; }
  void nodes(const Mesh& m) {
    s << "*NODE\n";
    for (size_t q = 0; q < m.X.size(); ++q)
      s << q + 1 << ", " << num(m.X[q][0]) << ", " << num(m.X[q][1]) << ", " << num(m.X[q][2]) << "\n";
  }
  void elements(const Mesh& m) {
    s << "*ELEMENT_SOLID\n";
    for (const Elem& e : m.elems) {
      s << e.id << ", " << e.pid;
      for (int64_t n : e.n) s << ", " << n;
      s << "\n";
    }
  }
  void part(int pid, int secid, int mid, int hgid = 0) {
    s << "*PART\npart " << pid << "\n" << pid << ", " << secid << ", " << mid << ", 0, " << hgid << "\n";
  }
  void section(int secid, int elform) { s << "*SECTION_SOLID\n" << secid << ", " << elform << "\n"; }
  void ogden(int mid, const MatRef& m) {
    s << "*MAT_OGDEN_RUBBER\n" << mid << ", " << num(m.rho) << ", " << num(m.pr) << ", 0\n";
    for (size_t j = 0; j < m.mu.size(); ++j) s << (j ? ", " : "") << num(m.mu[j]);
    s << "\n";
    for (size_t j = 0; j < m.alpha.size(); ++j) s << (j ? ", " : "") << num(m.alpha[j]);
    s << "\n";
    for (size_t k = 0; k < m.G.size(); ++k) s << num(m.G[k]) << ", " << num(m.beta[k]) << "\n";
  }
  void mat_elastic(int mid, double rho, double E, double nu) {
    s << "*MAT_ELASTIC\n" << mid << ", " << num(rho) << ", " << num(E) << ", " << num(nu) << "\n";
  }
  void hourglass(int hgid, int ihq, double qm, double q1 = 0.0, double q2 = 0.0) {
    s << "*HOURGLASS\n" << hgid << ", " << ihq << ", " << num(qm) << ", 0, " << num(q1) << ", " << num(q2) << "\n";
  }
  void no_bulk_viscosity() { s << "*CONTROL_BULK_VISCOSITY\n0.0, 0.0\n"; }
  void termination(double endtim, int64_t endcyc = 0) {
    s << "*CONTROL_TERMINATION\n" << num(endtim) << ", " << endcyc << "\n";
  }
  void timestep(double tssfac) { s << "*CONTROL_TIMESTEP\n0.0, " << num(tssfac) << "\n"; }
  void curve(int lcid, const std::vector<double>& a, const std::vector<double>& o) {
    s << "*DEFINE_CURVE\n" << lcid << ", 0, 1.0, 1.0, 0.0, 0.0\n";
    for (size_t q = 0; q < a.size(); ++q) s << num(a[q]) << ", " << num(o[q]) << "\n";
  }
  void node_set(int sid, const std::vector<int64_t>& ids) {
    s << "*SET_NODE_LIST\n" << sid << "\n";
    for (size_t q = 0; q < ids.size(); ++q) s << ids[q] << ((q % 8 == 7 || q + 1 == ids.size()) ? "\n" : ", ");
  }
  void spc_set(int sid, bool dx, bool dy, bool dz) {
    s << "*BOUNDARY_SPC_SET\n" << sid << ", 0, " << dx << ", " << dy << ", " << dz << ", 0, 0, 0\n";
  }
  void spc_node(int64_t nid, bool dx, bool dy, bool dz) {
    s << "*BOUNDARY_SPC_NODE\n" << nid << ", 0, " << dx << ", " << dy << ", " << dz << ", 0, 0, 0\n";
  }
  void motion_set(int sid, int dof, int vad, int lcid, double sf) {
    s << "*BOUNDARY_PRESCRIBED_MOTION_SET\n" << sid << ", " << dof << ", " << vad << ", " << lcid << ", "
      << num(sf) << "\n";
  }
  void motion_node(int64_t nid, int dof, int vad, int lcid, double sf) {
    s << "*BOUNDARY_PRESCRIBED_MOTION_NODE\n" << nid << ", " << dof << ", " << vad << ", " << lcid << ", "
      << num(sf) << "\n";
  }
  void initial_velocity_node(int64_t nid, double vx, double vy, double vz) {
    s << "*INITIAL_VELOCITY_NODE\n" << nid << ", " << num(vx) << ", " << num(vy) << ", " << num(vz) << "\n";
  }
  void body_z(int lcid, double sf) { s << "*LOAD_BODY_Z\n" << lcid << ", " << num(sf) << "\n"; }
  std::string write(const std::string& name) {
    s << "*END\n";
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("neckdyn_verification_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path p = dir / (name + ".k");
    std::ofstream f(p);
    f << s.str();
    return p.string();
  }
};

// ------------------------------------------------------------------------------------------
// Run helpers
struct SimRun {
  neckdyn::Model model;
  std::unique_ptr<neckdyn::Simulation> sim;
  std::vector<int32_t> solid_of_eid;  // element id -> Model::solids index (ids are 1..n)
  explicit SimRun(const std::string& deck, int threads = 0) : SimRun(deck, options(threads)) {}
  SimRun(const std::string& deck, const neckdyn::SimulationOptions& opt) {
    model = neckdyn::read_deck(deck);
    sim = std::make_unique<neckdyn::Simulation>(model, opt);
    int64_t maxid = 0;
    for (const auto& e : model.solids) maxid = std::max(maxid, e.id);
    solid_of_eid.assign(static_cast<size_t>(maxid + 1), -1);
    for (size_t i = 0; i < model.solids.size(); ++i) solid_of_eid[model.solids[i].id] = static_cast<int32_t>(i);
  }
  static neckdyn::SimulationOptions options(int threads) {
    neckdyn::SimulationOptions o;
    o.threads = threads;
    return o;
  }
  int32_t node(int64_t id) const { return model.node_index.at(id); }
  Eigen::Vector3d x(int64_t id) const {
    const auto& xs = sim->x();
    const int32_t i = node(id);
    return {xs[3 * i], xs[3 * i + 1], xs[3 * i + 2]};
  }
  Eigen::Vector3d v(int64_t id) const {
    const auto& vs = sim->v();
    const int32_t i = node(id);
    return {vs[3 * i], vs[3 * i + 1], vs[3 * i + 2]};
  }
  neckdyn::Simulation::ElementResult elem(int64_t eid) const { return sim->element_result(solid_of_eid.at(eid)); }
  // Own kinetic energy from the node masses and velocities.
  double kinetic() const {
    const auto& vs = sim->v();
    const auto& ms = sim->mass();
    double k = 0;
    for (size_t i = 0; i < ms.size(); ++i)
      k += 0.5 * ms[i] * (vs[3 * i] * vs[3 * i] + vs[3 * i + 1] * vs[3 * i + 1] + vs[3 * i + 2] * vs[3 * i + 2]);
    return k;
  }
  // Own internal energy from the element energy densities.
  double internal() const {
    double e = 0;
    for (size_t i = 0; i < model.solids.size(); ++i) {
      const auto r = sim->element_result(static_cast<int32_t>(i));
      e += r.energy_density * r.volume0;
    }
    return e;
  }
};

// Stretches of a hex cell from its corner positions (cell axes x, y, z).
inline std::array<double, 3> cell_stretch(const SimRun& r, const Mesh& m, int cell) {
  const auto& c = m.cell_corners[cell];
  // Hex order: x+ corners 1 2 5 6, y+ corners 2 3 6 7, z+ corners 4 5 6 7.
  const int plus[3][4] = {{1, 2, 5, 6}, {2, 3, 6, 7}, {4, 5, 6, 7}};
  const int minus[3][4] = {{0, 3, 4, 7}, {0, 1, 4, 5}, {0, 1, 2, 3}};
  const double h[3] = {m.lx / m.nx, m.ly / m.ny, m.lz / m.nz};
  std::array<double, 3> l{};
  for (int d = 0; d < 3; ++d) {
    double sp = 0, sm = 0;
    for (int q = 0; q < 4; ++q) {
      sp += r.x(c[plus[d][q]])(d);
      sm += r.x(c[minus[d][q]])(d);
    }
    l[d] = (sp - sm) / 4.0 / h[d];
  }
  return l;
}

}  // namespace ver
