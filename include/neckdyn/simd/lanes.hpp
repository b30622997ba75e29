// SIMD lanes: the one vector type family of the project. f64x4 is four doubles in one AVX
// register (a GCC vector extension; element-wise IEEE operations with the usual C++ operators,
// a double operand is broadcast); f64x8 is two of them, the eight lanes of a material block, as
// two independent dependency chains. Every function here acts lane by lane: a lane's result
// depends on that lane's inputs only, so a number does not depend on the lane it is computed in.
// Transcendentals: glibc's libmvec AVX2 variants where available (the same function for every
// lane and call: deterministic), scalar libm otherwise. Why GCC vectors and not a library:
// docs/architecture.md, "SIMD lanes".
#pragma once

#include <cmath>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"  // inline helpers pass vectors by value
#endif

#if defined(__AVX2__) && defined(__GLIBC__) && !defined(NECKDYN_NO_LIBMVEC)
#define NECKDYN_SIMD_LIBMVEC 1
extern "C" {
__m256d _ZGVdN4v_log(__m256d);
__m256d _ZGVdN4v_exp(__m256d);
__m256d _ZGVdN4v_expm1(__m256d);
__m256d _ZGVdN4v_acos(__m256d);
__m256d _ZGVdN4v_cos(__m256d);
}
#endif

namespace neckdyn::simd {

typedef double f64x4 __attribute__((vector_size(32)));
typedef long long m64x4 __attribute__((vector_size(32)));  // comparison masks (all ones: true)
inline constexpr int kWidth = 4;  // lanes of an f64x4
static_assert(sizeof(f64x4) == kWidth * sizeof(double), "4 doubles per vector");

// ---- f64x4 ----------------------------------------------------------------------------------
inline f64x4 load(const double* p) {
  f64x4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline void store(double* p, f64x4 a) { std::memcpy(p, &a, sizeof a); }
inline f64x4 make(double a, double b, double c, double d) { return f64x4{a, b, c, d}; }

// x on every lane of V (V = double: x itself), for code written once for scalars and lanes
template <class V>
inline V splat(double x);
template <>
inline double splat<double>(double x) { return x; }
template <>
inline f64x4 splat<f64x4>(double x) { return f64x4{x, x, x, x}; }

inline double sqrt(double a) { return std::sqrt(a); }
inline f64x4 sqrt(f64x4 a) {
  f64x4 r = a;
  for (int i = 0; i < kWidth; ++i) r[i] = std::sqrt(a[i]);
  return r;
}
inline f64x4 select(m64x4 m, f64x4 a, f64x4 b) { return m ? a : b; }  // m ? a : b per lane
// a finite (not NaN or inf): a * 0 is 0
inline m64x4 finite(f64x4 a) { return a * 0.0 == splat<f64x4>(0.0); }

// Cube root of a > 0: exp(log(a) / 3), then one Newton step y -= (y - a / y^2) / 3, which brings
// the few-ulp error of the exp-log form back to about 1 ulp. Scalar std::cbrt without libmvec.
#if defined(NECKDYN_SIMD_LIBMVEC)
inline f64x4 cbrt(f64x4 a) {
  const f64x4 y = (f64x4)_ZGVdN4v_exp((__m256d)((f64x4)_ZGVdN4v_log((__m256d)a) * (1.0 / 3.0)));
  return y - (y - a / (y * y)) * (1.0 / 3.0);
}
#else
inline f64x4 cbrt(f64x4 a) {
  f64x4 r = a;
  for (int i = 0; i < kWidth; ++i) r[i] = std::cbrt(a[i]);
  return r;
}
#endif

// ---- f64x8: the eight lanes of a block, lanes 0-3 in a, 4-7 in b --------------------------
struct f64x8 {
  f64x4 a, b;
};
struct m64x8 {
  m64x4 a, b;
};
inline f64x8 splat8(double x) { return f64x8{splat<f64x4>(x), splat<f64x4>(x)}; }
inline f64x8 load8(const double* p) {
  f64x8 v;
  __builtin_memcpy(&v.a, p, sizeof v.a);
  __builtin_memcpy(&v.b, p + 4, sizeof v.b);
  return v;
}
inline void store8(double* p, f64x8 v) {
  __builtin_memcpy(p, &v.a, sizeof v.a);
  __builtin_memcpy(p + 4, &v.b, sizeof v.b);
}
#define NECKDYN_SIMD_BINOP(op)                                                         \
  inline f64x8 operator op(f64x8 x, f64x8 y) { return f64x8{x.a op y.a, x.b op y.b}; } \
  inline f64x8 operator op(f64x8 x, double y) { return f64x8{x.a op y, x.b op y}; }    \
  inline f64x8 operator op(double x, f64x8 y) { return f64x8{x op y.a, x op y.b}; }
NECKDYN_SIMD_BINOP(+)
NECKDYN_SIMD_BINOP(-)
NECKDYN_SIMD_BINOP(*)
NECKDYN_SIMD_BINOP(/)
#undef NECKDYN_SIMD_BINOP
#define NECKDYN_SIMD_CMP(op)                                                           \
  inline m64x8 operator op(f64x8 x, f64x8 y) { return m64x8{x.a op y.a, x.b op y.b}; } \
  inline m64x8 operator op(f64x8 x, double y) { return m64x8{x.a op y, x.b op y}; }
NECKDYN_SIMD_CMP(<)
NECKDYN_SIMD_CMP(<=)
NECKDYN_SIMD_CMP(>)
NECKDYN_SIMD_CMP(!=)
#undef NECKDYN_SIMD_CMP
inline f64x8 operator-(f64x8 x) { return f64x8{-x.a, -x.b}; }
inline f64x8& operator+=(f64x8& x, f64x8 y) { return x = x + y; }
inline m64x8 operator&(m64x8 x, m64x8 y) { return m64x8{x.a & y.a, x.b & y.b}; }
inline m64x8 operator~(m64x8 x) { return m64x8{~x.a, ~x.b}; }
inline f64x8 select(m64x8 m, f64x8 x, f64x8 y) { return f64x8{m.a ? x.a : y.a, m.b ? x.b : y.b}; }
inline f64x8 abs(f64x8 x) {
  return f64x8{(f64x4)((m64x4)x.a & 0x7fffffffffffffffLL), (f64x4)((m64x4)x.b & 0x7fffffffffffffffLL)};
}
inline f64x8 max(f64x8 x, f64x8 y) { return select(x > y, x, y); }
inline f64x8 min(f64x8 x, f64x8 y) { return select(x > y, y, x); }

#if defined(__AVX__)
inline f64x8 sqrt(f64x8 x) {
  return f64x8{(f64x4)_mm256_sqrt_pd((__m256d)x.a), (f64x4)_mm256_sqrt_pd((__m256d)x.b)};
}
#else
inline f64x8 sqrt(f64x8 x) {
  for (int k = 0; k < 4; ++k) {
    x.a[k] = std::sqrt(x.a[k]);
    x.b[k] = std::sqrt(x.b[k]);
  }
  return x;
}
#endif

#if defined(NECKDYN_SIMD_LIBMVEC)
#define NECKDYN_SIMD_VMATH(name)                                                         \
  inline f64x8 name(f64x8 x) {                                                           \
    return f64x8{(f64x4)_ZGVdN4v_##name((__m256d)x.a), (f64x4)_ZGVdN4v_##name((__m256d)x.b)}; \
  }
#else
#define NECKDYN_SIMD_VMATH(name)                                                         \
  inline f64x8 name(f64x8 x) {                                                           \
    for (int k = 0; k < 4; ++k) {                                                        \
      x.a[k] = std::name(x.a[k]);                                                        \
      x.b[k] = std::name(x.b[k]);                                                        \
    }                                                                                    \
    return x;                                                                            \
  }
#endif
NECKDYN_SIMD_VMATH(log)
NECKDYN_SIMD_VMATH(expm1)
NECKDYN_SIMD_VMATH(acos)
NECKDYN_SIMD_VMATH(cos)
#undef NECKDYN_SIMD_VMATH

}  // namespace neckdyn::simd
