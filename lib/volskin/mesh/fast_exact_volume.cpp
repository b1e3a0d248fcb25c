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
#include <cmath>
#include <limits>

#include "mesh/fast_exact_bins.h"

namespace volskin {
namespace fast_exact {
namespace {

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
}  // namespace fast_exact

FastExactVolume::FastExactVolume(Rounding rounding, VolumeIsa isa)
    : rounding_(rounding), isa_(fast_exact::resolve(isa)) {}

void FastExactVolume::add_range(const uint32_t* tris, size_t count, const double* pos, bool global_ok, int global_e,
                                ExactSum& sum6) {
  const fast_exact::Kernel k = fast_exact::kernel_for(isa_);
  const size_t block = size_t(fast_exact::kBlockVectors) * size_t(k.lanes);
  fast_exact::LaneAcc acc;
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
      fast_exact::scan_triangles(t, n, pos, &mx, &mn);
      if (mx >= fast_exact::kInfBits) {
        sum6.add(std::numeric_limits<double>::quiet_NaN());  // poisons: the result is NaN
        return;
      }
      if (mx == 0) continue;  // all coordinates zero: nothing to add
      if (!fast_exact::window_exponent(mx, mn, &e)) {
        fast_exact::add_integer(t, n, pos, sum6);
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
      fast_exact::scan_triangles(t, n, pos, &mx, &mn);
      int eb;
      if (fast_exact::window_exponent(mx, mn, &eb) && eb < e) {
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
  const fast_exact::Kernel k = fast_exact::kernel_for(isa_);
  uint64_t mx = 0, mn = ~uint64_t(0);
  k.scan(positions, 3 * vertex_count, &mx, &mn);
  int e = 0;
  // One scale for everything when all coordinates are finite and within the
  // window; otherwise every block decides for itself.
  const bool global_ok = mx < fast_exact::kInfBits && mx != 0 && fast_exact::window_exponent(mx, mn, &e);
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
  const size_t vertex_count = size_t(fast_exact::kernel_for(v.isa()).max_index(triangles, 3 * triangle_count)) + 1;
  const TriangleRange all{0, triangle_count};
  return v.compute(triangles, &all, 1, positions, vertex_count, nullptr);
}

}  // namespace volskin