// Exact signed volume of triangle meshes at about the cost of the floating-point
// sum: V = 1/6 sum_t p1 . (p2 x p3), with the origin at (0,0,0) and the
// coordinates exactly as given -- what CGAL computes with Epeck (the sum of
// CGAL::volume(origin, p1, p2, p3)) -- but without rationals.
//
// How: coordinates are scaled by a power of two into (-1, 1); each of the six
// triple products of a triangle is split exactly into four doubles by fma
// (a b = h + l, h c = p + e1, l c = p2 + e2); each part goes through two
// error-free Fast2Sum bins of its size class (fixed-exponent accumulators in
// the manner of Rump-Ogita-Oishi / ReproBLAS, vectorised over triangles); every
// block of triangles the bins are flushed as exact integers into an ExactSum,
// the integer superaccumulator, which rounds once at the end, S / 6 included.
// Whatever the bins cannot hold is never dropped: a block whose products reach
// below the last bin is redone with those leftovers added to the ExactSum (or
// first at its own, smaller scale); one whose nonzero coordinates span more
// than 306 binades, or all lie below 2^-1023, is summed by exact integer
// products. So every finite input gives the exact value
// rounded once; a non-finite coordinate gives NaN.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mesh/exact_sum.h"

namespace volskin {

/// Triangles [first, first + count) of an index-triple array.
struct TriangleRange {
  size_t first = 0, count = 0;
};

/// Which kernel runs. Auto takes the widest the CPU has; the others exist for
/// tests and benchmarks (an unavailable one falls back to the next narrower).
enum class VolumeIsa { Auto, Scalar, Avx2, Avx512 };

/// The exact volume engine; holds its scratch (no allocation at all: a few
/// fixed-size accumulators), so one instance serves any number of calls.
/// Not thread-safe: one per thread.
class FastExactVolume {
public:
  /// `rounding`: NearestEven gives the correctly rounded volume; TowardZero
  /// gives what CGAL::to_double of the Epeck value gives (ExactVolume's
  /// numbers, bit for bit).
  explicit FastExactVolume(Rounding rounding = Rounding::NearestEven, VolumeIsa isa = VolumeIsa::Auto);

  /// Exact volumes of `range_count` triangle ranges of `triangles` (index
  /// triples into `positions`, 3 doubles per vertex, every index <
  /// `vertex_count`). `per_range[i]` gets range i's exact volume rounded once
  /// (may be null); returns the exact sum of the exact range volumes, rounded
  /// once. A range that uses a non-finite coordinate gets NaN, and so does the
  /// total; a volume beyond the double range is +-inf. Any finite coordinates
  /// are handled exactly: huge, tiny and subnormal ones go through scaled or
  /// integer paths and never lose a bit. Throws nothing.
  double compute(const uint32_t* triangles, const TriangleRange* ranges, size_t range_count, const double* positions,
                 size_t vertex_count, double* per_range);

  /// The exact 6 x volume of the last compute()'s total (for merging
  /// partial results of several threads: ExactSum::merge, then round_div6).
  const ExactSum& last_total6() const { return total6_; }

  /// The kernel actually used.
  VolumeIsa isa() const { return isa_; }

  /// How the last compute() went, for tests and benchmarks: blocks through
  /// the binned kernel (of which rescaled: redone at the block's own, smaller
  /// scale), blocks redone with the leftover spill (bits below the last bin),
  /// blocks summed by the integer product path (coordinates spanning more than
  /// ~300 binades, or subnormal).
  struct Stats {
    size_t fast_blocks = 0, rescaled_blocks = 0, careful_blocks = 0, integer_blocks = 0;
  };
  const Stats& stats() const { return stats_; }

private:
  void add_range(const uint32_t* triangles, size_t count, const double* positions, bool global_ok, int global_e,
                 ExactSum& sum6);

  Rounding rounding_;
  VolumeIsa isa_;
  ExactSum range6_, total6_;
  Stats stats_;
};

/// Exact signed volume of `triangle_count` triangles (index triples into
/// `positions`, 3 doubles per vertex), correctly rounded to nearest; NaN when
/// a coordinate it uses is not finite. Reads the indices once more to find
/// how many vertices they use.
double exact_signed_volume(const uint32_t* triangles, size_t triangle_count, const double* positions);

}  // namespace volskin
