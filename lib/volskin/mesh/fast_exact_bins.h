// The fast exact volume's shared pieces (fast_exact_volume.cpp and
// fast_exact_kernels.cpp): the bins, the per-lane integer accumulators and
// the kernels' entry points, one set per instruction set.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

#include "mesh/exact_sum.h"
#include "mesh/fast_exact_volume.h"

namespace volskin {
namespace fast_exact {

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

// One instruction set's kernels: a block of triangles through the bins
// (fast: false when bits fall below the last bin; careful: with those spilled
// into the ExactSum), the scan of a coordinate array's largest and smallest
// nonzero |value| (as bits), the largest index of an index array.
struct Kernel {
  bool (*fast)(const uint32_t*, size_t, const double*, double, LaneAcc&, ExactSum*, int);
  bool (*careful)(const uint32_t*, size_t, const double*, double, LaneAcc&, ExactSum*, int);
  void (*scan)(const double*, size_t, uint64_t*, uint64_t*);
  uint32_t (*max_index)(const uint32_t*, size_t);
  int lanes;
};

/// The kernel set `want` asks for where the CPU has it, else the next narrower.
VolumeIsa resolve(VolumeIsa want);
Kernel kernel_for(VolumeIsa isa);

}  // namespace fast_exact
}  // namespace volskin
