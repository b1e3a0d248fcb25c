// Exactness here depends on every rounding being the one written: a compiler
// that fused a product into a following addition (GCC contracts by default,
// even with -std=c++17) would break the error-free transformations.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "mesh/fast_exact_volume.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define VOLSKIN_X86_KERNELS 1
#include <immintrin.h>
#endif

namespace volskin {

namespace {

// The bins. Coordinates are scaled into (-1, 1), so for every product
// |p| <= 1, |e1|, |p2| <= 2^-53 and |e2| <= 2^-106. Each class of parts has two
// bins, A = 1.5 * 2^s + (a multiple of g = 2^(s-52)):
//
//   bin  part    s     deposits per lane per block   catches bits down to
//   0    p       9     192  (each <= 1)
//   1    p      -35    192  (each <= 2^-44)          2^-87
//   2    e1,p2  -43    384  (each <= 2^-53)
//   3    e1,p2  -86    384  (each <= 2^-96)          2^-138
//   4    e2     -97    192  (each <= 2^-106)
//   5    e2     -141   192  (each <= 2^-150)         2^-193
//
// s is chosen so that (deposits x largest deposit) < 2^(s-1): A then stays in
// (2^s, 2^(s+1)), its last bit stays g, Fast2Sum stays exact (|A| > 2^s >
// |x|), a leftover is at most g / 2 (the next bin's "largest deposit"), and
// A - 1.5 * 2^s is an integer count of g below 2^51. Nothing is left after the
// second bin for a product whose exponent (scaled) is at least about -33:
// the bits of p, e1 + p2 and e2 reach down to about 2^(e-52), 2^(e-105) and
// 2^(e-158). Smaller products (a factor ~30 binades below the largest
// coordinate) leave bits, and their block is redone with the spill.
constexpr int kBins = 6, kMaxLanes = 8;
// A vector of triangles: 6 deposits into bins 0, 1, 4, 5 and 12 into 2, 3. The
// bins hold 32 vectors (the table); blocks are 8, so that a sliver of tiny
// coordinates (e.g. 1e-17 from double trigonometry) sends fewer triangles down
// the careful path: 1.7x faster on such a mesh, the same elsewhere (measured).
constexpr int kBlockVectors = 8;
constexpr int kBinExp[kBins] = {9, -35, -43, -86, -97, -141};
// 1.5 * 2^s and 2^(52 - s), written out (no constexpr ldexp in C++17).
constexpr double kSigma[kBins] = {0x1.8p+9, 0x1.8p-35, 0x1.8p-43, 0x1.8p-86, 0x1.8p-97, 0x1.8p-141};
constexpr double kUnitInv[kBins] = {0x1p+43, 0x1p+87, 0x1p+95, 0x1p+138, 0x1p+149, 0x1p+193};
// Scaled coordinates below 2^-306 could make an error term fall under 2^-1074
// (3 * (306 + 52) = 1074): such blocks take the integer path.
constexpr int kWindow = 306;

// Per-lane integer totals of the flushed bins, all at one scale 2^(3E).
struct LaneAcc {
  int64_t v[kBins][kMaxLanes];
  int blocks = 0;  // flushes since the last spill (each adds < 2^51 per lane)
  int e = std::numeric_limits<int>::min();
  LaneAcc() { std::memset(v, 0, sizeof v); }
  void spill(ExactSum& sum6) {
    for (int k = 0; k < kBins; ++k) {
      int64_t t = 0;  // 64 flushes x 8 lanes x 2^51 < 2^60
      for (int i = 0; i < kMaxLanes; ++i) t += v[k][i], v[k][i] = 0;
      if (t != 0) sum6.add_int64_scaled(t, kBinExp[k] - 52 + 3 * e);
    }
    blocks = 0;
  }
};

inline uint64_t bits_of(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
inline double double_of(uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
constexpr uint64_t kSignBit = uint64_t(1) << 63;
constexpr uint64_t kInfBits = 0x7ff0000000000000u;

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
    const __m256d n = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(a, _mm256_set1_pd(kSigma[k])),
                                                  _mm256_set1_pd(kUnitInv[k])),
                                    magic);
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
    const __m512i v = _mm512_cvtpd_epi64(
        _mm512_mul_pd(_mm512_sub_pd(a, _mm512_set1_pd(kSigma[k])), _mm512_set1_pd(kUnitInv[k])));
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

struct Kernel {
  bool (*fast)(const uint32_t*, size_t, const double*, double, LaneAcc&, ExactSum*, int);
  bool (*careful)(const uint32_t*, size_t, const double*, double, LaneAcc&, ExactSum*, int);
  void (*scan)(const double*, size_t, uint64_t*, uint64_t*);
  uint32_t (*max_index)(const uint32_t*, size_t);
  int lanes;
};

VolumeIsa resolve(VolumeIsa want) {
#if VOLSKIN_X86_KERNELS
  const bool has512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                      __builtin_cpu_supports("avx512vl");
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

// max |c| < 2^E; false when the nonzero coordinates span more than the
// window below 2^E (or 2^-E is not a double).
bool window_exponent(uint64_t max_bits, uint64_t min_bits, int* e) {
  std::frexp(double_of(max_bits), e);
  return *e >= -1023 && double_of(min_bits) >= std::ldexp(1.0, *e - kWindow);
}

void add_integer(const uint32_t* t, size_t n, const double* pos, ExactSum& sum6) {
  for (size_t i = 0; i < n; ++i) {
    const double* a = pos + size_t(t[3 * i]) * 3;
    const double* b = pos + size_t(t[3 * i + 1]) * 3;
    const double* c = pos + size_t(t[3 * i + 2]) * 3;
    sum6.add_product3(a[0], b[1], c[2]);
    sum6.add_product3(-a[0], b[2], c[1]);
    sum6.add_product3(a[1], b[2], c[0]);
    sum6.add_product3(-a[1], b[0], c[2]);
    sum6.add_product3(a[2], b[0], c[1]);
    sum6.add_product3(-a[2], b[1], c[0]);
  }
}

}  // namespace

FastExactVolume::FastExactVolume(Rounding rounding, VolumeIsa isa) : rounding_(rounding), isa_(resolve(isa)) {}

namespace {

// Largest and smallest nonzero |coordinate| of the triangles' vertices.
void scan_triangles(const uint32_t* t, size_t n, const double* pos, uint64_t* max_bits, uint64_t* min_bits) {
  uint64_t mx = 0, mn = ~uint64_t(0);
  for (size_t i = 0; i < 3 * n; ++i)
    for (int j = 0; j < 3; ++j) {
      const uint64_t c = bits_of(pos[size_t(t[i]) * 3 + j]) & ~kSignBit;
      mx = std::max(mx, c);
      if (c != 0) mn = std::min(mn, c);
    }
  *max_bits = mx;
  *min_bits = mn;
}

}  // namespace

void FastExactVolume::add_range(const uint32_t* tris, size_t count, const double* pos, bool global_ok, int global_e,
                                ExactSum& sum6) {
  const Kernel k = kernel_for(isa_);
  const size_t block = size_t(kBlockVectors) * size_t(k.lanes);
  LaneAcc acc;
  // Without one scale for the whole array, every block is scanned for its
  // own; also after a block turned out much smaller than the whole (a small
  // part near the origin), so that its products reach the bins.
  bool per_block = !global_ok;
  for (size_t b = 0; b < count; b += block) {
    const size_t n = std::min(block, count - b);
    const uint32_t* t = tris + 3 * b;
    int e = global_e;
    if (per_block) {
      uint64_t mx, mn;
      scan_triangles(t, n, pos, &mx, &mn);
      if (mx >= kInfBits) {
        sum6.add(std::numeric_limits<double>::quiet_NaN());  // poisons: the result is NaN
        return;
      }
      if (mx == 0) continue;  // all coordinates zero: nothing to add
      if (!window_exponent(mx, mn, &e)) {
        add_integer(t, n, pos, sum6);
        ++stats_.integer_blocks;
        continue;
      }
    }
    auto use_scale = [&](int ex) {
      if (ex != acc.e) {
        acc.spill(sum6);
        acc.e = ex;
      }
      return std::ldexp(1.0, -ex);
    };
    double scale = use_scale(e);
    bool done = k.fast(t, n, pos, scale, acc, nullptr, 0);
    if (!done && !per_block) {
      // Bits below the last bin: first try the block's own, smaller scale.
      uint64_t mx, mn;
      scan_triangles(t, n, pos, &mx, &mn);
      int eb;
      if (window_exponent(mx, mn, &eb) && eb < e) {
        e = eb;
        scale = use_scale(e);
        done = k.fast(t, n, pos, scale, acc, nullptr, 0);
        if (done) ++stats_.rescaled_blocks;
        if (eb <= global_e - 8) per_block = true;
      }
    }
    if (done) {
      ++stats_.fast_blocks;
    } else {
      k.careful(t, n, pos, scale, acc, &sum6, 3 * e);
      ++stats_.careful_blocks;
    }
    if (++acc.blocks == 64) acc.spill(sum6);
  }
  acc.spill(sum6);
}

double FastExactVolume::compute(const uint32_t* triangles, const TriangleRange* ranges, size_t range_count,
                                const double* positions, size_t vertex_count, double* per_range) {
  stats_ = Stats();
  total6_.clear();
  const Kernel k = kernel_for(isa_);
  uint64_t mx = 0, mn = ~uint64_t(0);
  k.scan(positions, 3 * vertex_count, &mx, &mn);
  int e = 0;
  // One scale for everything when all coordinates are finite and within the
  // window; otherwise every block decides for itself.
  const bool global_ok = mx < kInfBits && mx != 0 && window_exponent(mx, mn, &e);
  for (size_t i = 0; i < range_count; ++i) {
    range6_.clear();
    if (mx != 0) add_range(triangles + 3 * ranges[i].first, ranges[i].count, positions, global_ok, e, range6_);
    if (per_range) per_range[i] = range6_.round_div6(rounding_);
    total6_.merge(range6_);
  }
  return total6_.round_div6(rounding_);
}

double exact_signed_volume(const uint32_t* triangles, size_t triangle_count, const double* positions) {
  if (triangle_count == 0) return 0;
  FastExactVolume v;
  const size_t vertex_count = size_t(kernel_for(v.isa()).max_index(triangles, 3 * triangle_count)) + 1;
  const TriangleRange all{0, triangle_count};
  return v.compute(triangles, &all, 1, positions, vertex_count, nullptr);
}

}  // namespace volskin
