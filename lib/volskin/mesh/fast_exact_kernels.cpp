// Exactness here depends on every rounding being the one written: a compiler
// that fused a product into a following addition (GCC contracts by default,
// even with -std=c++17) would break the error-free transformations.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh/fast_exact_bins.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define VOLSKIN_X86_KERNELS 1
#include <immintrin.h>
#endif

namespace volskin {
namespace fast_exact {
namespace {

// ---------------------------------------------------------------- scalar
namespace scalar {
struct V {
  using T = double;
  using M = uint64_t;
  static constexpr int L = 1;
  static T set1(double x) { return x; }
  static T add(T a, T b) { return a + b; }
  static T sub(T a, T b) { return a - b; }
  static T sub_alt(T a, T b) { return a - b; }
  static T mul(T a, T b) { return a * b; }
  static T fms(T a, T b, T c) { return std::fma(a, b, -c); }
  static T neg(T a) { return -a; }
  static M m_zero() { return 0; }
  static M m_or3(M m, T x, T y) { return m | bits_of(x) | bits_of(y); }
  static bool m_any(M m) { return (m & ~kSignBit) != 0; }
  static void load9(const uint32_t* t, size_t, const double* pos, T* c) {
    for (int v = 0; v < 3; ++v)
      for (int j = 0; j < 3; ++j) c[3 * v + j] = pos[size_t(t[v]) * 3 + j];
  }
  static void spill(T x, ExactSum* s, int e) {
    if (x != 0) s->add_scaled(x, e);
  }
  static void flush(T a, int k, int64_t* lanes) { lanes[0] += int64_t((a - kSigma[k]) * kUnitInv[k]); }
  static size_t scan_block(const double*, size_t, uint64_t*, uint64_t*) { return 0; }
};
using T = V::T;
#include "mesh/fast_exact_volume_kernel.inc"
}  // namespace scalar

#if VOLSKIN_X86_KERNELS
// Each kernel is compiled for its own instruction set (target regions), and
// chosen at run time (resolve()).
#if !defined(__clang__)
// GCC 12's own intrinsic headers trip -W(maybe-)uninitialized (`__m256d __Y = __Y`).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
// ---------------------------------------------------------------- AVX2 + FMA
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
namespace avx2 {
struct V {
  using T = __m256d;
  using M = __m256d;
  static constexpr int L = 4;
  static T set1(double x) { return _mm256_set1_pd(x); }
  static T add(T a, T b) { return _mm256_add_pd(a, b); }
  static T sub(T a, T b) { return _mm256_sub_pd(a, b); }
  static T sub_alt(T a, T b) { return _mm256_sub_pd(a, b); }
  static T mul(T a, T b) { return _mm256_mul_pd(a, b); }
  static T fms(T a, T b, T c) { return _mm256_fmsub_pd(a, b, c); }
  static T neg(T a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
  static M m_zero() { return _mm256_setzero_pd(); }
  static M m_or3(M m, T x, T y) { return _mm256_or_pd(_mm256_or_pd(m, x), y); }
  static bool m_any(M m) {
    const __m256i b = _mm256_castpd_si256(_mm256_andnot_pd(_mm256_set1_pd(-0.0), m));
    return !_mm256_testz_si256(b, b);
  }
  // Vertex rows (x, y, z, 0) by masked loads (no read past the array), then a
  // 4 x 4 transpose into x, y, z vectors per corner.
  static void load9(const uint32_t* t, size_t valid, const double* pos, T* c) {
    const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
    for (int v = 0; v < 3; ++v) {
      __m256d r[4];
      for (size_t l = 0; l < 4; ++l)
        r[l] = l < valid ? _mm256_maskload_pd(pos + size_t(t[3 * l + v]) * 3, xyz) : _mm256_setzero_pd();
      const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]);  // x0 x1 z0 z1
      const __m256d t1 = _mm256_unpackhi_pd(r[0], r[1]);  // y0 y1 -  -
      const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]);
      const __m256d t3 = _mm256_unpackhi_pd(r[2], r[3]);
      c[3 * v] = _mm256_permute2f128_pd(t0, t2, 0x20);
      c[3 * v + 1] = _mm256_permute2f128_pd(t1, t3, 0x20);
      c[3 * v + 2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    }
  }
  static void spill(T x, ExactSum* s, int e) {
    if (_mm256_movemask_pd(_mm256_cmp_pd(x, _mm256_setzero_pd(), _CMP_NEQ_UQ)) == 0) return;
    alignas(32) double lane[4];
    _mm256_store_pd(lane, x);
    for (double d : lane)
      if (d != 0) s->add_scaled(d, e);
  }
  static void flush(T a, int k, int64_t* lanes) {
    // |count| < 2^51: adding 1.5 * 2^52 puts it in the low mantissa bits.
    const __m256d magic = _mm256_set1_pd(0x1.8p52);
    const __m256d n =
        _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(a, _mm256_set1_pd(kSigma[k])), _mm256_set1_pd(kUnitInv[k])), magic);
    const __m256i v = _mm256_sub_epi64(_mm256_castpd_si256(n), _mm256_castpd_si256(magic));
    __m256i* p = reinterpret_cast<__m256i*>(lanes);
    _mm256_storeu_si256(p, _mm256_add_epi64(_mm256_loadu_si256(p), v));
  }
  // scan_doubles over the first multiple of 8 values; returns how many.
  static size_t scan_block(const double* p, size_t n, uint64_t* max_bits, uint64_t* min_bits) {
    const __m256d sign = _mm256_set1_pd(-0.0), inf = _mm256_set1_pd(INFINITY), zero = _mm256_setzero_pd();
    const __m256d dmax = _mm256_set1_pd(DBL_MAX);
    __m256d mx0 = zero, mx1 = zero, mn0 = inf, mn1 = inf, bad = zero;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      const __m256d a = _mm256_andnot_pd(sign, _mm256_loadu_pd(p + i));
      const __m256d b = _mm256_andnot_pd(sign, _mm256_loadu_pd(p + i + 4));
      bad = _mm256_or_pd(bad, _mm256_or_pd(_mm256_cmp_pd(a, dmax, _CMP_NLE_UQ), _mm256_cmp_pd(b, dmax, _CMP_NLE_UQ)));
      mx0 = _mm256_max_pd(mx0, a);
      mx1 = _mm256_max_pd(mx1, b);
      mn0 = _mm256_min_pd(mn0, _mm256_blendv_pd(a, inf, _mm256_cmp_pd(a, zero, _CMP_EQ_OQ)));
      mn1 = _mm256_min_pd(mn1, _mm256_blendv_pd(b, inf, _mm256_cmp_pd(b, zero, _CMP_EQ_OQ)));
    }
    alignas(32) double hi[4], lo[4];
    _mm256_store_pd(hi, _mm256_max_pd(mx0, mx1));
    _mm256_store_pd(lo, _mm256_min_pd(mn0, mn1));
    uint64_t mx = *max_bits, mn = *min_bits;
    for (int l = 0; l < 4; ++l) {
      mx = std::max(mx, bits_of(hi[l]));
      if (lo[l] != INFINITY) mn = std::min(mn, bits_of(lo[l]));
    }
    if (_mm256_movemask_pd(bad)) mx = kInfBits;
    *max_bits = mx;
    *min_bits = mn;
    return i;
  }
};
using T = V::T;
#include "mesh/fast_exact_volume_kernel.inc"
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

// ---------------------------------------------------------------- AVX-512
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx2,fma")
#endif
namespace avx512 {
struct V {
  using T = __m512d;
  using M = __m512i;
  static constexpr int L = 8;
  static T set1(double x) { return _mm512_set1_pd(x); }
  static T add(T a, T b) { return _mm512_add_pd(a, b); }
  static T sub(T a, T b) { return _mm512_sub_pd(a, b); }
  // a - b, rounded once, on the multiply-add units: -(b * 1) + a.
  static T sub_alt(T a, T b) { return _mm512_fnmadd_pd(b, _mm512_set1_pd(1.0), a); }
  static T mul(T a, T b) { return _mm512_mul_pd(a, b); }
  static T fms(T a, T b, T c) { return _mm512_fmsub_pd(a, b, c); }
  static T neg(T a) { return _mm512_xor_pd(a, _mm512_set1_pd(-0.0)); }
  static M m_zero() { return _mm512_setzero_si512(); }
  static M m_or3(M m, T x, T y) {
    return _mm512_ternarylogic_epi64(m, _mm512_castpd_si512(x), _mm512_castpd_si512(y), 0xfe);
  }
  static bool m_any(M m) { return _mm512_test_epi64_mask(m, _mm512_set1_epi64(int64_t(~kSignBit))) != 0; }
  static __m256d row(const uint32_t* t, size_t l, int v, const double* pos) {
    return _mm256_maskz_loadu_pd(0x7, pos + size_t(t[3 * l + v]) * 3);  // x y z 0, no read past the array
  }
  // Vertex rows, two per register, then an 8 x 4 transpose into x, y, z
  // vectors per corner (faster than gathers here).
  static void load9(const uint32_t* t, size_t valid, const double* pos, T* c) {
    const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    for (int v = 0; v < 3; ++v) {
      __m256d r[8];
      if (valid >= 8) {
        for (size_t l = 0; l < 8; ++l) r[l] = row(t, l, v, pos);
      } else {
        for (size_t l = 0; l < 8; ++l) r[l] = l < valid ? row(t, l, v, pos) : _mm256_setzero_pd();
      }
      const __m512d a = _mm512_insertf64x4(_mm512_castpd256_pd512(r[0]), r[4], 1);  // x0 y0 z0 0 x4 y4 z4 0
      const __m512d b = _mm512_insertf64x4(_mm512_castpd256_pd512(r[1]), r[5], 1);
      const __m512d d = _mm512_insertf64x4(_mm512_castpd256_pd512(r[2]), r[6], 1);
      const __m512d e = _mm512_insertf64x4(_mm512_castpd256_pd512(r[3]), r[7], 1);
      const __m512d t0 = _mm512_unpacklo_pd(a, b), t1 = _mm512_unpackhi_pd(a, b);  // x0 x1 z0 z1 x4.. / y0 y1 0 0 y4..
      const __m512d t2 = _mm512_unpacklo_pd(d, e), t3 = _mm512_unpackhi_pd(d, e);
      c[3 * v] = _mm512_permutex2var_pd(t0, lo, t2);
      c[3 * v + 1] = _mm512_permutex2var_pd(t1, lo, t3);
      c[3 * v + 2] = _mm512_permutex2var_pd(t0, hi, t2);
    }
  }
  static void spill(T x, ExactSum* s, int e) {
    if (_mm512_cmp_pd_mask(x, _mm512_setzero_pd(), _CMP_NEQ_UQ) == 0) return;
    alignas(64) double lane[8];
    _mm512_store_pd(lane, x);
    for (double d : lane)
      if (d != 0) s->add_scaled(d, e);
  }
  static void flush(T a, int k, int64_t* lanes) {
    const __m512i v =
        _mm512_cvtpd_epi64(_mm512_mul_pd(_mm512_sub_pd(a, _mm512_set1_pd(kSigma[k])), _mm512_set1_pd(kUnitInv[k])));
    _mm512_storeu_si512(lanes, _mm512_add_epi64(_mm512_loadu_si512(lanes), v));
  }
  // scan_doubles over the first multiple of 16 values; returns how many. On
  // the bit patterns: max of |x|, and min of |x| - 1 (zero wraps to the top).
  static size_t scan_block(const double* p, size_t n, uint64_t* max_bits, uint64_t* min_bits) {
    const __m512i abs = _mm512_set1_epi64(int64_t(~kSignBit)), one = _mm512_set1_epi64(1);
    __m512i mx0 = _mm512_setzero_si512(), mx1 = mx0, mn0 = _mm512_set1_epi64(-1), mn1 = mn0;
    size_t i = 0;
    for (; i + 16 <= n; i += 16) {
      const __m512i a = _mm512_and_si512(_mm512_loadu_si512(p + i), abs);
      const __m512i b = _mm512_and_si512(_mm512_loadu_si512(p + i + 8), abs);
      mx0 = _mm512_max_epu64(mx0, a);
      mx1 = _mm512_max_epu64(mx1, b);
      mn0 = _mm512_min_epu64(mn0, _mm512_sub_epi64(a, one));
      mn1 = _mm512_min_epu64(mn1, _mm512_sub_epi64(b, one));
    }
    const uint64_t mx = _mm512_reduce_max_epu64(_mm512_max_epu64(mx0, mx1));
    const uint64_t mn = _mm512_reduce_min_epu64(_mm512_min_epu64(mn0, mn1)) + 1;  // all zeros: back to 0
    *max_bits = std::max(*max_bits, mx);
    if (mn != 0) *min_bits = std::min(*min_bits, mn);
    return i;
  }
};
using T = V::T;
#include "mesh/fast_exact_volume_kernel.inc"
}  // namespace avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#pragma GCC diagnostic pop
#endif
#endif  // VOLSKIN_X86_KERNELS

}  // namespace

VolumeIsa resolve(VolumeIsa want) {
#if VOLSKIN_X86_KERNELS
  const bool has512 =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  const bool has2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if ((want == VolumeIsa::Auto || want == VolumeIsa::Avx512) && has512) return VolumeIsa::Avx512;
  if (want != VolumeIsa::Scalar && has2) return VolumeIsa::Avx2;
#else
  (void)want;
#endif
  return VolumeIsa::Scalar;
}

Kernel kernel_for(VolumeIsa isa) {
#if VOLSKIN_X86_KERNELS
  if (isa == VolumeIsa::Avx512)
    return {avx512::run_block<false>, avx512::run_block<true>, avx512::scan_doubles, avx512::max_index, 8};
  if (isa == VolumeIsa::Avx2)
    return {avx2::run_block<false>, avx2::run_block<true>, avx2::scan_doubles, avx2::max_index, 4};
#endif
  (void)isa;
  return {scalar::run_block<false>, scalar::run_block<true>, scalar::scan_doubles, scalar::max_index, 1};
}

}  // namespace fast_exact
}  // namespace volskin
