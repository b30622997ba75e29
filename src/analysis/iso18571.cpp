// ISO/TS 18571 objective rating. Equations and sources: docs/rating.md.
#include "neckdyn/analysis/iso18571.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "neckdyn/errors.hpp"

namespace neckdyn::analysis {

namespace {

void check_pair(const std::vector<double>& T, const std::vector<double>& C, std::size_t min_n,
                const char* what) {
  if (T.size() != C.size())
    throw std::invalid_argument(std::string(what) + ": reference and comparison curves differ in "
                                "length (" + std::to_string(T.size()) + " vs " +
                                std::to_string(C.size()) + " samples)");
  if (T.size() < min_n)
    throw std::invalid_argument(std::string(what) + ": need at least " + std::to_string(min_n) +
                                " samples, got " + std::to_string(T.size()));
  for (std::size_t i = 0; i < T.size(); ++i)
    if (!std::isfinite(T[i]) || !std::isfinite(C[i]))
      throw std::invalid_argument(std::string(what) + ": non-finite value at sample " +
                                  std::to_string(i));
}

void check_params(const Iso18571Params& p) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("ISO 18571 parameters: " + m); };
  if (!(p.a0 >= 0 && p.b0 > p.a0)) bad("need 0 <= a0 < b0");
  if (!(p.kZ > 0 && p.kP > 0 && p.kM > 0)) bad("exponents kZ, kP, kM must be > 0");
  if (!(p.epsP > 0 && p.epsP < 1)) bad("epsP must be in (0, 1)");
  if (!(p.epsM > 0 && p.epsS > 0)) bad("epsM and epsS must be > 0");
  if (!(p.dtwBand > 0)) bad("dtwBand must be > 0");
  double w = p.wZ + p.wP + p.wM + p.wS;
  if (p.wZ < 0 || p.wP < 0 || p.wM < 0 || p.wS < 0 || std::abs(w - 1.0) > 1e-9)
    bad("weights must be >= 0 and sum to 1");
}

// Correlation of two equal-length segments with the edge cases of the reference implementations:
// fewer than 2 points or a constant segment -> 1 if identical else 0.
double segment_corr(const double* a, const double* b, std::size_t n) {
  if (n >= 2) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < n; ++i) { ma += a[i]; mb += b[i]; }
    ma /= double(n); mb /= double(n);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double da = a[i] - ma, db = b[i] - mb;
      sab += da * db; saa += da * da; sbb += db * db;
    }
    double r = sab / std::sqrt(saa * sbb);
    if (std::isfinite(r)) return r;
  }
  return std::equal(a, a + n, b) ? 1.0 : 0.0;
}

double l1_ratio(double num, double den) {
  if (den == 0) return num == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return num / den;
}

}  // namespace

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("pearson: curves differ in length");
  std::size_t n = a.size();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) { ma += a[i]; mb += b[i]; }
  ma /= double(n); mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double da = a[i] - ma, db = b[i] - mb;
    sab += da * db; saa += da * da; sbb += db * db;
  }
  if (saa == 0 || sbb == 0) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

double corridor_score(const std::vector<double>& T, const std::vector<double>& C,
                      const Iso18571Params& p) {
  check_pair(T, C, 1, "ISO 18571 corridor");
  const std::size_t n = T.size();
  double tnorm = 0;
  for (double v : T) tnorm = std::max(tnorm, std::abs(v));
  double sum = 0;
  if (tnorm == 0) {
    for (std::size_t i = 0; i < n; ++i) sum += (C[i] == T[i]) ? 1.0 : 0.0;
    return sum / double(n);
  }
  const double di = p.a0 * tnorm, dout = p.b0 * tnorm;
  for (std::size_t i = 0; i < n; ++i) {
    double d = std::abs(T[i] - C[i]);
    if (d < di) sum += 1.0;
    else if (d > dout) sum += 0.0;
    else sum += std::pow((dout - d) / (dout - di), p.kZ);
  }
  return sum / double(n);
}

PhaseAlignment phase_alignment(const std::vector<double>& T, const std::vector<double>& C,
                               const Iso18571Params& p) {
  check_pair(T, C, 1, "ISO 18571 phase");
  const std::size_t N = T.size();
  PhaseAlignment out;
  out.rho = segment_corr(T.data(), C.data(), N);
  // floor with a small guard so that e.g. 0.2*1500 = 300 exactly is not lost to rounding
  const auto kmax = static_cast<std::size_t>(std::floor(p.epsP * double(N) + 1e-9));
  for (std::size_t k = 1; k <= kmax && k < N; ++k) {
    double left = segment_corr(T.data(), C.data() + k, N - k);   // T[0:N-k] vs C[k:N]
    if (left > out.rho) { out.rho = left; out.shift = k; out.direction = -1; }
    double right = segment_corr(T.data() + k, C.data(), N - k);  // T[k:N] vs C[0:N-k]
    if (right > out.rho) { out.rho = right; out.shift = k; out.direction = +1; }
  }
  const std::size_t k = out.shift, m = N - k;
  if (out.direction <= 0) {
    out.T.assign(T.begin(), T.begin() + std::ptrdiff_t(m));
    out.C.assign(C.begin() + std::ptrdiff_t(k), C.end());
  } else {
    out.T.assign(T.begin() + std::ptrdiff_t(k), T.end());
    out.C.assign(C.begin(), C.begin() + std::ptrdiff_t(m));
  }
  return out;
}

double phase_score(std::size_t shift, std::size_t N, const Iso18571Params& p) {
  if (shift == 0) return 1.0;
  const double lim = p.epsP * double(N);
  if (double(shift) >= lim) return 0.0;
  return std::pow((lim - double(shift)) / lim, p.kP);
}

std::size_t dtw_radius(std::size_t n, double band) {
  auto r = static_cast<std::size_t>(std::ceil(band * double(n)));
  return std::min(n, std::max<std::size_t>(1, r));
}

std::vector<std::pair<std::size_t, std::size_t>> dtw_path(const std::vector<double>& C,
                                                          const std::vector<double>& T,
                                                          std::size_t radius) {
  if (C.size() != T.size()) throw std::invalid_argument("dtw_path: curves differ in length");
  if (C.empty()) throw std::invalid_argument("dtw_path: empty curves");
  if (radius < 1) throw std::invalid_argument("dtw_path: radius must be >= 1");
  const std::size_t n = C.size();
  const std::size_t r = std::min(radius, n);
  // Banded storage: row i holds columns j = i - (r-1) ... i + (r-1) at offset j - i + (r-1).
  const std::size_t w = 2 * r - 1;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> prev(w, inf), cur(w, inf);
  std::vector<std::uint8_t> dir(n * w, 0);  // 0 start, 1 vertical, 2 horizontal, 3 diagonal
  auto off = [&](std::size_t i, std::size_t j) { return j + (r - 1) - i; };  // valid if |i-j|<r
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(cur.begin(), cur.end(), inf);
    const std::size_t jlo = (i >= r - 1) ? i - (r - 1) : 0;
    const std::size_t jhi = std::min(n - 1, i + (r - 1));
    for (std::size_t j = jlo; j <= jhi; ++j) {
      const double c = (C[i] - T[j]) * (C[i] - T[j]);
      const std::size_t o = off(i, j);
      if (i == 0 && j == 0) { cur[o] = c; dir[o] = 0; continue; }
      // predecessors: vertical (i-1, j) -> prev row at offset o+1; horizontal (i, j-1) -> cur row
      // at o-1; diagonal (i-1, j-1) -> prev row at o. The first one in the band is taken even
      // when its cost is infinite (squared differences of huge values overflow), so that every
      // cell has a way back; a later one replaces it only when strictly cheaper.
      double best = inf;
      std::uint8_t d = 0;
      auto consider = [&](double cost, std::uint8_t dd) {
        if (d == 0 || cost < best) { best = cost; d = dd; }
      };
      if (i > 0 && o + 1 < w) consider(prev[o + 1], 1);
      if (j > 0 && o > 0) consider(cur[o - 1], 2);
      if (i > 0 && j > 0) consider(prev[o], 3);
      cur[o] = c + best;
      dir[i * w + o] = d;
    }
    std::swap(prev, cur);
  }
  std::vector<std::pair<std::size_t, std::size_t>> path;
  std::size_t i = n - 1, j = n - 1;
  path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    switch (dir[i * w + off(i, j)]) {
      case 1: --i; break;
      case 2: --j; break;
      case 3: --i; --j; break;
      default: NECKDYN_ASSERT(false, "dtw_path: broken back-tracking");
    }
    path.emplace_back(i, j);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

double magnitude_error(const std::vector<double>& T, const std::vector<double>& C,
                       const Iso18571Params& p) {
  check_pair(T, C, 1, "ISO 18571 magnitude");
  const auto path = dtw_path(C, T, dtw_radius(T.size(), p.dtwBand));
  double num = 0, den = 0;
  for (auto [i, j] : path) {
    num += std::abs(C[i] - T[j]);
    den += std::abs(T[j]);
  }
  return l1_ratio(num, den);
}

double magnitude_score(double eM, const Iso18571Params& p) {
  if (eM == 0) return 1.0;
  if (eM > p.epsM) return 0.0;
  return std::pow((p.epsM - eM) / p.epsM, p.kM);
}

std::vector<double> smoothed_slope(const std::vector<double>& y) {
  const std::size_t n = y.size();
  if (n < 2) throw std::invalid_argument("smoothed_slope: need at least 2 samples");
  std::vector<double> g(n);
  g[0] = y[1] - y[0];
  g[n - 1] = y[n - 1] - y[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) g[i] = 0.5 * (y[i + 1] - y[i - 1]);
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = std::min<std::size_t>({4, i, n - 1 - i});
    double sum = 0;
    for (std::size_t k = i - h; k <= i + h; ++k) sum += g[k];
    s[i] = sum / double(2 * h + 1);
  }
  return s;
}

double slope_error(const std::vector<double>& T, const std::vector<double>& C) {
  check_pair(T, C, 2, "ISO 18571 slope");
  const auto dT = smoothed_slope(T), dC = smoothed_slope(C);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < dT.size(); ++i) {
    num += std::abs(dC[i] - dT[i]);
    den += std::abs(dT[i]);
  }
  return l1_ratio(num, den);
}

double slope_score(double eS, const Iso18571Params& p) {
  if (eS <= 0) return 1.0;
  if (eS >= p.epsS) return 0.0;
  return (p.epsS - eS) / p.epsS;
}

Iso18571Result iso18571_rate(const std::vector<double>& T, const std::vector<double>& C,
                             const Iso18571Params& p) {
  check_pair(T, C, 3, "ISO 18571 rating");
  check_params(p);
  Iso18571Result r;
  r.Z = corridor_score(T, C, p);
  const PhaseAlignment ph = phase_alignment(T, C, p);
  r.shift = ph.shift;
  r.direction = ph.direction;
  r.rho = ph.rho;
  r.EP = phase_score(ph.shift, T.size(), p);
  r.eM = magnitude_error(ph.T, ph.C, p);
  r.EM = magnitude_score(r.eM, p);
  r.eS = ph.T.size() >= 2 ? slope_error(ph.T, ph.C) : (ph.T == ph.C ? 0.0 : 1e300);
  r.ES = slope_score(r.eS, p);
  r.R = p.wZ * r.Z + p.wP * r.EP + p.wM * r.EM + p.wS * r.ES;
  return r;
}

Grade iso18571_grade(double R) {
  if (R > 0.94) return Grade::excellent;
  if (R > 0.80) return Grade::good;
  if (R > 0.58) return Grade::fair;
  return Grade::poor;
}

std::string to_string(Grade g) {
  switch (g) {
    case Grade::excellent: return "excellent";
    case Grade::good: return "good";
    case Grade::fair: return "fair";
    case Grade::poor: return "poor";
  }
  return "poor";
}

ResampledPair resample_pair(const std::vector<double>& ta, const std::vector<double>& ya,
                            const std::vector<double>& tb, const std::vector<double>& yb,
                            double t0, double t1, double rate_hz, double uniform_rel_tol) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("resample_pair: rate must be > 0");
  if (!(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1))
    throw std::invalid_argument("resample_pair: window needs t0 < t1");
  auto check = [&](const std::vector<double>& t, const std::vector<double>& y, const char* name) {
    const std::string nm(name);
    if (t.size() != y.size())
      throw std::invalid_argument("resample_pair: series " + nm + " has " +
                                  std::to_string(t.size()) + " times but " +
                                  std::to_string(y.size()) + " values");
    if (t.size() < 2) throw std::invalid_argument("resample_pair: series " + nm + " needs >= 2 samples");
    for (std::size_t i = 1; i < t.size(); ++i)
      if (!(t[i] > t[i - 1]))
        throw std::invalid_argument("resample_pair: time of series " + nm +
                                    " is not strictly increasing at sample " + std::to_string(i));
    if (uniform_rel_tol >= 0) {
      const double mean = (t.back() - t.front()) / double(t.size() - 1);
      for (std::size_t i = 1; i < t.size(); ++i)
        if (std::abs((t[i] - t[i - 1]) - mean) > uniform_rel_tol * mean)
          throw std::invalid_argument("resample_pair: series " + nm +
                                      " is not uniformly sampled (step " +
                                      std::to_string(t[i] - t[i - 1]) + " at sample " +
                                      std::to_string(i) + ", mean step " + std::to_string(mean) +
                                      ")");
    }
    const double slack = 1e-9 * (t1 - t0);
    if (t.front() > t0 + slack || t.back() < t1 - slack)
      throw std::invalid_argument("resample_pair: series " + nm + " covers [" +
                                  std::to_string(t.front()) + ", " + std::to_string(t.back()) +
                                  "], not the window [" + std::to_string(t0) + ", " +
                                  std::to_string(t1) + "]");
  };
  check(ta, ya, "a");
  check(tb, yb, "b");
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  ResampledPair out;
  out.t.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.t[k] = t0 + double(k) * dt;
  auto interp = [&](const std::vector<double>& t, const std::vector<double>& y) {
    std::vector<double> v(n);
    std::size_t s = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double x = std::clamp(out.t[k], t.front(), t.back());
      while (s + 2 < t.size() && t[s + 1] < x) ++s;
      const double u = (x - t[s]) / (t[s + 1] - t[s]);
      v[k] = y[s] + std::clamp(u, 0.0, 1.0) * (y[s + 1] - y[s]);
    }
    return v;
  };
  out.a = interp(ta, ya);
  out.b = interp(tb, yb);
  return out;
}

}  // namespace neckdyn::analysis
