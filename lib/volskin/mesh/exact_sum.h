// An exact accumulator for sums of doubles and of products of three doubles
// (a Kulisch-style fixed-point superaccumulator in the manner of Neal's xsum
// "small" accumulator): every add is exact, rounding happens once, when a
// result is asked for. Only the C++ standard library.
#pragma once

#include <cstddef>
#include <cstdint>

namespace volskin {

/// How an exact value becomes a double.
enum class Rounding {
  NearestEven,  // correctly rounded to nearest, ties to even (IEEE default)
  TowardZero,   // truncated, as GMP's mpq_get_d -- hence CGAL's to_double of Epeck's FT -- does
                // (including its +-inf, not +-DBL_MAX, for values beyond the double range)
};

/// Holds any value sum_i c_i * 2^e_i exactly, for terms anywhere in
/// [2^-3328, 2^3200): every finite double, every product of three finite
/// doubles (whose exact value lies in [2^-3222, 2^3072)), and sums of up to
/// 2^64 of them (merged partials count their terms). A non-finite input, or a scaled term outside that range,
/// poisons the sum: results are then NaN (never a wrong number).
/// Fixed size (about 1.7 KB), no allocation; copyable.
class ExactSum {
public:
  ExactSum() { clear(); }

  /// Back to exactly zero (and unpoisoned).
  void clear();

  /// Adds x exactly. x = +-inf or NaN poisons the sum.
  void add(double x) { add_scaled(x, 0); }

  /// Adds x * 2^e exactly (x finite; e such that the term lies in range).
  void add_scaled(double x, int e);

  /// Adds v * 2^e exactly.
  void add_int64_scaled(int64_t v, int e);

  /// Adds the exact product a * b * c (no rounding, whatever the exponents:
  /// products that would overflow or underflow in double are still exact).
  void add_product3(double a, double b, double c);

  /// Adds another accumulator's exact value (per-thread partials).
  void merge(const ExactSum& other);

  /// True when a non-finite or out-of-range term was added.
  bool poisoned() const { return poisoned_; }

  /// -1, 0 or +1: the sign of the exact value (0 when poisoned).
  int sign() const;

  /// The exact value rounded once to double (+-inf beyond the double range;
  /// NaN when poisoned).
  double round_to_double(Rounding mode = Rounding::NearestEven) const;

  /// The exact value divided by 6, rounded once: the long division by 3 is
  /// exact in the integer representation and its remainder only feeds the
  /// sticky bit, so this is the correctly rounded (or truncated) S / 6.
  double round_div6(Rounding mode = Rounding::NearestEven) const;

  /// Exact comparison of values (false when either is poisoned).
  bool equals(const ExactSum& other) const;

  static constexpr int kLowExp = -3328;   // weight of bit 0 of chunk 0
  static constexpr int kChunkBits = 32;
  static constexpr int kChunks = 204;     // covers [2^-3328, 2^3200)

private:
  // Chunk i holds a signed count of units 2^(kLowExp + 32 i). Between
  // normalisations a chunk may exceed 32 bits ("carry-save"): every add adds
  // less than 2^32 to any chunk, so after n adds |chunk| < (n + 1) 2^32, and
  // normalising every 2^30 adds keeps all chunks far below 2^63.
  static constexpr int64_t kMaxAdds = int64_t(1) << 30;
  // Adds (or subtracts) the integer with 32-bit digits d[0..n) times 2^lsb_exp.
  void add_digits(const uint32_t* d, int n, int lsb_exp, bool negative);
  void normalize();
  void note_add() {
    if (++adds_ >= kMaxAdds) normalize();
  }
  // The exact value as sign and magnitude digits d[lo..top] (d[top] != 0),
  // without changing *this; returns the sign (0: zero, d untouched).
  int digits_of(uint32_t* d, int* lo, int* top) const;
  static double round_digits(const uint32_t* d, int lo, int top, int sign, bool sticky, int lsb_exp, Rounding mode);

  int64_t chunk_[kChunks];
  int lo_ = kChunks, hi_ = -1;  // chunks that may be nonzero: [lo_, hi_]
  int64_t adds_ = 0;            // adds since the last normalisation
  bool poisoned_ = false;
};

}  // namespace volskin
