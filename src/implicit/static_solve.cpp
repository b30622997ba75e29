// The implicit static solve (include/neckdyn/implicit/static_solve.hpp; docs/theory.md,
// "Implicit statics").
#include "neckdyn/implicit/static_solve.hpp"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Core>
#include <fmt/format.h>

#include "neckdyn/solver/static_problem.hpp"

namespace neckdyn {

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The finite-difference step of a column: sqrt(machine epsilon) times the model size for a
// length, times one radian for a rotation.
constexpr double kRelativeStep = 1.5e-8;

// The tangent's structure (both triangles, column-compressed; rows sorted) and the colouring of
// its columns: columns of one colour touch disjoint rows and are perturbed in one force pass.
struct Structure {
  int n = 0;
  std::vector<int> col_ptr, row;   // full pattern
  std::vector<int> owner_of;       // [dof] owner
  std::vector<std::vector<int>> colours;       // [colour] node owners
  std::vector<std::vector<int>> body_colours;  // [colour] one body owner each
  std::vector<uint8_t> body_row;               // [dof] a rigid-body dof
  int passes = 0;                  // force passes per tangent

  explicit Structure(const StaticProblem& P) : n(P.size()) {
    const int no = P.owner_count();
    owner_of.assign(n, -1);
    for (int o = 0; o < no; ++o)
      for (int j : P.owner_dofs(o)) owner_of[j] = o;
    col_ptr.assign(n + 1, 0);
    for (int j = 0; j < n; ++j) {
      int count = 0;
      for (int w : P.owner_neighbours(owner_of[j])) count += static_cast<int>(P.owner_dofs(w).size());
      col_ptr[j + 1] = col_ptr[j] + count;
    }
    row.reserve(col_ptr[n]);
    for (int j = 0; j < n; ++j)
      for (int w : P.owner_neighbours(owner_of[j]))
        for (int i : P.owner_dofs(w)) row.push_back(i);
    // Columns of a rigid body: one colour per body (a body touches many nodes). Columns of the
    // nodes: a greedy distance-2 colouring of the node owners through node owners only (two
    // nodes of one colour share no node neighbour); the rows of the bodies are not read from
    // the node passes but taken from the body columns by symmetry, K(body, node) = K(node, body).
    std::vector<int> colour(no, -1), mark;
    for (int o = 0; o < no; ++o) {
      if (P.owner_is_body(o)) {
        body_colours.push_back({o});
        continue;
      }
      for (int w : P.owner_neighbours(o)) {
        if (P.owner_is_body(w)) continue;
        for (int z : P.owner_neighbours(w))
          if (colour[z] >= 0) {
            if (static_cast<int>(mark.size()) <= colour[z]) mark.resize(colour[z] + 1, -1);
            mark[colour[z]] = o;
          }
      }
      int c = 0;
      while (c < static_cast<int>(mark.size()) && mark[c] == o) ++c;
      colour[o] = c;
      if (static_cast<int>(colours.size()) <= c) colours.resize(c + 1);
      colours[c].push_back(o);
    }
    body_row.assign(n, 0);
    for (int o = 0; o < no; ++o)
      if (P.owner_is_body(o))
        for (int j : P.owner_dofs(o)) body_row[j] = 1;
    for (const auto* list : {&colours, &body_colours})
      for (const auto& group : *list) {
        size_t most = 0;
        for (int o : group) most = std::max(most, P.owner_dofs(o).size());
        passes += static_cast<int>(most);
      }
  }
  int find(int i, int j) const {  // position of (i, j) in the pattern, -1 if absent
    const auto b = row.begin() + col_ptr[j], e = row.begin() + col_ptr[j + 1];
    const auto it = std::lower_bound(b, e, i);
    return it != e && *it == i ? static_cast<int>(it - row.begin()) : -1;
  }
};

// CHOLMOD with its workspace; frees everything on destruction.
class Cholmod {
 public:
  Cholmod() {
    cholmod_start(&cm_);
    cm_.print = 0;
    cm_.error_handler = nullptr;
  }
  ~Cholmod() {
    if (L_) cholmod_free_factor(&L_, &cm_);
    if (A_) cholmod_free_sparse(&A_, &cm_);
    cholmod_finish(&cm_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  // The upper triangle of the symmetric stiffness S = -(K + K^T)/2, K the tangent of the residual.
  void set_matrix(const Structure& st, const std::vector<double>& K) {
    const int n = st.n;
    if (!A_) {
      size_t nz = 0;
      for (int j = 0; j < n; ++j)
        for (int q = st.col_ptr[j]; q < st.col_ptr[j + 1]; ++q) nz += st.row[q] <= j;
      A_ = cholmod_allocate_sparse(n, n, nz, 1, 1, 1, CHOLMOD_REAL, &cm_);
      if (!A_) throw SolverError("CHOLMOD: out of memory for the tangent");
      int* Ap = static_cast<int*>(A_->p);
      int* Ai = static_cast<int*>(A_->i);
      int k = 0;
      for (int j = 0; j < n; ++j) {
        Ap[j] = k;
        for (int q = st.col_ptr[j]; q < st.col_ptr[j + 1]; ++q)
          if (st.row[q] <= j) Ai[k++] = st.row[q];
      }
      Ap[n] = k;
      upper_.clear();
      for (int j = 0; j < n; ++j)
        for (int q = st.col_ptr[j]; q < st.col_ptr[j + 1]; ++q)
          if (st.row[q] <= j) upper_.push_back({q, st.find(j, st.row[q])});
    }
    double* Ax = static_cast<double*>(A_->x);
    for (size_t k = 0; k < upper_.size(); ++k) Ax[k] = -0.5 * (K[upper_[k].first] + K[upper_[k].second]);
  }
  int64_t nonzeros() const { return A_ ? static_cast<int64_t>(A_->nzmax) : 0; }

  // Factors the matrix: supernodal LL^T; when it is not positive definite, simplicial LDL^T.
  // Returns false with `minor` (an original column) when the LDL^T pivot there is zero.
  bool factor(int& minor, bool& ldlt) {
    ldlt = false;
    if (!L_ || L_->is_super == 0) {
      if (L_) cholmod_free_factor(&L_, &cm_);
      cm_.supernodal = CHOLMOD_SUPERNODAL;
      cm_.final_ll = 1;
      L_ = cholmod_analyze(A_, &cm_);
      if (!L_) throw SolverError("CHOLMOD: analysis failed (out of memory?)");
      lnz_ = cm_.lnz;
      fl_ = cm_.fl;
    }
    cholmod_factorize(A_, L_, &cm_);
    peak_memory_ = std::max(peak_memory_, static_cast<double>(cm_.memory_usage));
    if (cm_.status == CHOLMOD_OK) return true;
    if (cm_.status != CHOLMOD_NOT_POSDEF) throw SolverError(fmt::format("CHOLMOD: factorization failed (status {})", cm_.status));
    // Not positive definite: LDL^T (no pivoting beyond the fill-reducing ordering).
    cholmod_free_factor(&L_, &cm_);
    cm_.supernodal = CHOLMOD_SIMPLICIAL;
    cm_.final_ll = 0;
    L_ = cholmod_analyze(A_, &cm_);
    if (!L_) throw SolverError("CHOLMOD: analysis failed (out of memory?)");
    cholmod_factorize(A_, L_, &cm_);
    peak_memory_ = std::max(peak_memory_, static_cast<double>(cm_.memory_usage));
    ldlt = true;
    const int* Perm = static_cast<const int*>(L_->Perm);
    if (cm_.status == CHOLMOD_NOT_POSDEF) {  // a zero pivot
      minor = Perm[L_->minor];
      return false;
    }
    // A pivot that is zero to rounding: |D_kk| against the diagonal of the matrix.
    const int* Lp = static_cast<const int*>(L_->p);
    const double* Lx = static_cast<const double*>(L_->x);
    const int* Ap = static_cast<const int*>(A_->p);
    const int* Ai = static_cast<const int*>(A_->i);
    const double* Ax = static_cast<const double*>(A_->x);
    std::vector<double> diag(A_->ncol, 0.0);
    double dmax = 0.0;
    for (size_t j = 0; j < A_->ncol; ++j)
      for (int q = Ap[j]; q < Ap[j + 1]; ++q)
        if (Ai[q] == static_cast<int>(j)) diag[j] = std::fabs(Ax[q]);
    for (double d : diag) dmax = std::max(dmax, d);
    for (size_t k = 0; k < L_->n; ++k)
      if (std::fabs(Lx[Lp[k]]) <= 1e-12 * dmax) {
        minor = Perm[k];
        return false;
      }
    return true;
  }
  VectorXd solve(const VectorXd& rhs) {
    const int n = static_cast<int>(rhs.size());
    cholmod_dense* b = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &cm_);
    std::copy(rhs.data(), rhs.data() + n, static_cast<double*>(b->x));
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, L_, b, &cm_);
    VectorXd out(n);
    if (!x) {
      cholmod_free_dense(&b, &cm_);
      throw SolverError("CHOLMOD: solve failed");
    }
    std::copy(static_cast<double*>(x->x), static_cast<double*>(x->x) + n, out.data());
    cholmod_free_dense(&x, &cm_);
    cholmod_free_dense(&b, &cm_);
    return out;
  }
  double lnz() const { return lnz_; }
  double flops() const { return fl_; }
  double peak_memory() const { return peak_memory_; }

 private:
  cholmod_common cm_{};
  cholmod_sparse* A_ = nullptr;
  cholmod_factor* L_ = nullptr;
  std::vector<std::pair<int, int>> upper_;  // [upper entry] positions of K(i, j), K(j, i)
  double lnz_ = 0.0, fl_ = 0.0, peak_memory_ = 0.0;
};

struct Solver {
  StaticProblem& P;
  const ControlImplicit& c;
  const StaticSolveOptions& opt;
  Structure st;
  Cholmod chol;
  std::vector<double> K;
  std::vector<double> h;  // [dof] finite-difference step
  StaticSolveResult res;

  Solver(StaticProblem& p, const ControlImplicit& controls, const StaticSolveOptions& o)
      : P(p), c(controls), opt(o), st(p) {
    K.assign(st.row.size(), 0.0);
    h.resize(st.n);
    for (int j = 0; j < st.n; ++j) h[j] = kRelativeStep * (P.is_rotation(j) ? 1.0 : P.length_scale());
    res.unknowns = st.n;
    res.colours = st.passes;
  }

  void residual(const VectorXd& u, double t, VectorXd& r) {
    P.residual(u, t, r);
    ++res.force_passes;
  }

  // K = dr/du at u by forward differences, one force pass per colour and component (the rows
  // of the bodies in node columns from the body columns: see Structure).
  void tangent(const VectorXd& u, const VectorXd& r, double t) {
    const auto t0 = Clock::now();
    VectorXd up = u, rp;
    auto passes = [&](const std::vector<std::vector<int>>& groups, bool body_rows) {
      for (const auto& group : groups) {
        size_t most = 0;
        for (int o : group) most = std::max(most, P.owner_dofs(o).size());
        for (size_t q = 0; q < most; ++q) {
          for (int o : group)
            if (q < P.owner_dofs(o).size()) {
              const int j = P.owner_dofs(o)[q];
              up[j] = u[j] + h[j];
            }
          residual(up, t, rp);
          for (int o : group)
            if (q < P.owner_dofs(o).size()) {
              const int j = P.owner_dofs(o)[q];
              up[j] = u[j];
              for (int k = st.col_ptr[j]; k < st.col_ptr[j + 1]; ++k)
                if (body_rows || !st.body_row[st.row[k]]) K[k] = (rp[st.row[k]] - r[st.row[k]]) / h[j];
            }
        }
      }
    };
    passes(st.colours, false);
    passes(st.body_colours, true);
    for (int j = 0; j < st.n; ++j) {
      if (st.body_row[j]) continue;
      for (int k = st.col_ptr[j]; k < st.col_ptr[j + 1]; ++k)
        if (st.body_row[st.row[k]]) K[k] = K[st.find(j, st.row[k])];
    }
    ++res.tangents;
    res.tangent_wall += seconds_since(t0);
  }

  // The Newton direction: S du = r with S = -(K + K^T)/2.
  VectorXd direction(const VectorXd& r, bool& ldlt) {
    const auto t0 = Clock::now();
    chol.set_matrix(st, K);
    res.nonzeros = chol.nonzeros();
    // A dof with no stiffness at all: nothing holds it.
    double dmax = 0.0;
    std::vector<double> diag(st.n);
    for (int j = 0; j < st.n; ++j) {
      const int q = st.find(j, j);
      diag[j] = q >= 0 ? std::fabs(K[q]) : 0.0;
      dmax = std::max(dmax, diag[j]);
    }
    for (int j = 0; j < st.n; ++j)
      if (!(diag[j] > 1e-14 * dmax))
        throw SolverError(fmt::format("implicit statics: the tangent is singular: {} has no stiffness (no element, "
                                      "spring, joint or constraint holds it); constrain it or give it support",
                                      P.dof_name(j)));
    int minor = -1;
    if (!chol.factor(minor, ldlt))
      throw SolverError(fmt::format("implicit statics: the tangent is singular at {} (a zero pivot: a mechanism "
                                    "through this dof; constrain it or give it support)",
                                    P.dof_name(minor)));
    const bool first = res.factor_nonzeros == 0.0;
    res.factor_nonzeros = chol.lnz();
    res.factor_flops = chol.flops();
    res.factor_memory = chol.peak_memory();
    VectorXd du = chol.solve(r);
    res.factor_wall += seconds_since(t0);
    if (first && !opt.quiet)
      std::fprintf(stderr,
                   "preload: tangent %d x %d, %lld nonzeros (upper triangle); CHOLMOD %s: factor %.4g nonzeros (fill "
                   "%.2f), %.3g flops, peak memory %.1f MiB; first tangent %.2f s, factor and solve %.2f s\n",
                   st.n, st.n, static_cast<long long>(res.nonzeros), ldlt ? "simplicial LDL^T" : "supernodal LL^T",
                   res.factor_nonzeros, res.factor_nonzeros / static_cast<double>(std::max<int64_t>(1, res.nonzeros)),
                   res.factor_flops, res.factor_memory / 1048576.0, res.tangent_wall, res.factor_wall);
    return du;
  }

  void record(const NewtonIteration& it) {
    res.history.push_back(it);
    if (opt.csv) {
      std::fprintf(opt.csv, "implicit,%d,%.9e,%d,%.9e,%.9e,%.9e,%.9e,%.6g,%s\n", it.step, it.time, it.iteration,
                   it.residual, it.residual_ratio, it.displacement_ratio, it.energy_ratio, it.line_search,
                   it.ldlt ? "LDLt" : "LLt");
      std::fflush(opt.csv);
    }
    if (!opt.quiet)
      std::fprintf(stderr,
                   "preload: step %3d  t %.4e  iteration %2d  |r| %.4e  |r|/|r0| %.3e  du ratio %.3e  energy ratio "
                   "%.3e  s %.3g%s\n",
                   it.step, it.time, it.iteration, it.residual, it.residual_ratio, it.displacement_ratio,
                   it.energy_ratio, it.line_search, it.ldlt ? "  (LDLt)" : "");
  }

  // One load step to pseudo-time t from the base: the increment u; false when not converged
  // within ILIMIT x MAXREF iterations or the force pass failed on every line-search trial.
  bool newton(int step, double t, VectorXd& u, std::string& why) {
    u = VectorXd::Zero(st.n);
    VectorXd r;
    residual(u, t, r);
    const double r0 = r.norm();
    NewtonIteration it0{step, 0, t, r0, 1.0, 0.0, 0.0, 0.0, false};
    record(it0);
    if (r0 <= c.abstol) return true;
    const int max_it = std::max(1, c.ilimit) * std::max(1, c.maxref);
    double e1 = 0.0;
    for (int k = 1; k <= max_it; ++k) {
      tangent(u, r, t);
      bool ldlt = false;
      const VectorXd du = direction(r, ldlt);
      // Line search on g(s) = du . r(u + s du): accepted when |g(s)| <= LSTOL |g(0)|.
      const double g0 = du.dot(r);
      double s = 1.0, best_s = 0.0, best_g = std::fabs(g0);
      VectorXd r_s, r_best;
      double s_prev = 0.0, g_prev = g0;
      bool any = false;
      for (int ls = 0; ls < 8; ++ls) {
        bool ok = true;
        try {
          residual(u + s * du, t, r_s);
        } catch (const SolverError&) {
          ok = false;  // an element inverted on the way: a shorter step
        }
        if (!ok) {
          s *= 0.5;
          continue;
        }
        const double g = du.dot(r_s);
        if (!any || std::fabs(g) < best_g) {
          best_s = s;
          best_g = std::fabs(g);
          r_best = r_s;
          any = true;
        }
        if (std::fabs(g) <= c.lstol * std::fabs(g0) || c.nsolvr == 1) break;
        // secant towards g = 0, kept in (0, 1]
        double s_new = g != g_prev ? s - g * (s - s_prev) / (g - g_prev) : 0.5 * s;
        if (!(s_new > 0.0)) s_new = 0.5 * s;
        s_new = std::clamp(s_new, 0.05 * s, 1.0);
        s_prev = s;
        g_prev = g;
        s = s_new;
      }
      if (!any) {
        why = fmt::format("the force pass failed on every line-search trial (iteration {})", k);
        return false;
      }
      const VectorXd step_u = best_s * du;
      const double e = std::fabs(step_u.dot(r));
      if (k == 1) e1 = e;
      u += step_u;
      r = r_best;
      NewtonIteration it{step, k, t, r.norm(), r.norm() / r0,
                         u.norm() > 0.0 ? step_u.norm() / u.norm() : 0.0, e1 > 0.0 ? e / e1 : 0.0, best_s, ldlt};
      record(it);
      ++res.iterations;
      if (c.nsolvr == 1) return true;
      if (it.residual <= c.abstol) return true;
      if (it.displacement_ratio <= c.dctol && it.energy_ratio <= c.ectol && it.residual_ratio <= c.rctol) return true;
    }
    why = fmt::format("not converged within ILIMIT x MAXREF = {} iterations (|r|/|r0| = {:.3e}, displacement ratio "
                      "{:.3e} > DCTOL {:.3g} or energy ratio {:.3e} > ECTOL {:.3g})",
                      max_it, res.history.back().residual_ratio, res.history.back().displacement_ratio, c.dctol,
                      res.history.back().energy_ratio, c.ectol);
    return false;
  }
};

}  // namespace

StaticSolveResult solve_static(Simulation& sim, const ControlImplicit& controls, const StaticSolveOptions& options) {
  const auto start = Clock::now();
  StaticProblem P(sim);
  Solver S(P, controls, options);
  const double t_end = options.t_end;
  if (options.csv) {
    std::fprintf(options.csv, "phase,step,time,iteration,residual,residual_ratio,displacement_ratio,energy_ratio,"
                              "line_search,factor\n");
    std::fflush(options.csv);
  }
  if (!options.quiet)
    std::fprintf(stderr, "preload: implicit statics to t = %.6g: %d unknowns, %d force passes per tangent\n", t_end,
                 S.st.n, S.st.passes);
  if (S.st.n > 0) {
    double dt = controls.dt0 > 0.0 ? std::min(controls.dt0, t_end) : t_end;
    const double dtmin = controls.dtmin > 0.0 ? controls.dtmin : 1e-3 * dt;
    const double dtmax = controls.dtmax > 0.0 ? controls.dtmax : t_end;
    double t = 0.0;
    int step = 0;
    while (t < t_end * (1.0 - 1e-12)) {
      const double t1 = std::min(t + dt, t_end);
      ++step;
      Eigen::VectorXd u;
      std::string why;
      const int it_before = S.res.iterations;
      if (S.newton(step, t1, u, why)) {
        P.rebase(u);
        t = t1;
        ++S.res.steps;
        if (controls.iauto == 1) {
          const int its = S.res.iterations - it_before;
          if (its < controls.iteopt - controls.itewin) dt = std::min(dtmax, 1.5 * dt);
          else if (its > controls.iteopt + controls.itewin) dt = std::max(dtmin, 0.5 * dt);
        }
        continue;
      }
      if (controls.iauto == 1 && dt > dtmin * (1.0 + 1e-12)) {
        if (!options.quiet)
          std::fprintf(stderr, "preload: step %d to t = %.6g failed (%s); step %.4g -> %.4g\n", step, t1, why.c_str(),
                       dt, std::max(dtmin, 0.5 * dt));
        dt = std::max(dtmin, 0.5 * dt);
        continue;
      }
      throw SolverError(fmt::format("{}{}implicit statics: load step {} to t = {:.6g} {}", controls.file,
                                    controls.file.empty() ? "" : fmt::format(":{}: ", controls.line), step, t1, why));
    }
  }
  P.commit(t_end);
  S.res.wall = seconds_since(start);
  return S.res;
}

double tangent_check(Simulation& sim, const ControlImplicit& controls, double t) {
  StaticProblem P(sim);
  StaticSolveOptions opt;
  opt.quiet = true;
  Solver S(P, controls, opt);
  const int n = S.st.n;
  const VectorXd u = VectorXd::Zero(n);
  VectorXd r, rp, rm;
  S.residual(u, t, r);
  S.tangent(u, r, t);
  double worst = 0.0, scale = 0.0;
  std::vector<VectorXd> columns(n);
  for (int j = 0; j < n; ++j) {
    VectorXd up = u, um = u;
    up[j] += S.h[j];
    um[j] -= S.h[j];
    S.residual(up, t, rp);
    S.residual(um, t, rm);
    columns[j] = (rp - rm) / (2.0 * S.h[j]);
    scale = std::max(scale, columns[j].cwiseAbs().maxCoeff());
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int q = S.st.find(i, j);
      const double k = q >= 0 ? S.K[q] : 0.0;
      worst = std::max(worst, std::fabs(k - columns[j][i]));
    }
  P.commit(0.0);
  return scale > 0.0 ? worst / scale : 0.0;
}

}  // namespace neckdyn
