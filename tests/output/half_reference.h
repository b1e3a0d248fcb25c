// An independent reference for IEEE binary16 ("half"): every finite half
// decoded from its bit pattern by the definition, and round-to-nearest-even
// by search. Used to check OpenEXR/Imath's conversion and ours.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace test {

/// The value of the non-negative finite half with bits `b` (< 0x7C00).
inline double half_value(uint16_t b) {
  const int e = b >> 10, m = b & 0x3FF;
  return e == 0 ? std::ldexp(double(m), -24) : std::ldexp(double(1024 + m), e - 25);
}

/// x rounded to the nearest half, ties to the even bit pattern; +-inf when
/// |x| >= 65520 (the midpoint between 65504 and 2^16).
inline double nearest_half(double x) {
  static const std::vector<double> table = [] {
    std::vector<double> t;
    for (uint32_t b = 0; b < 0x7C00; ++b) t.push_back(half_value(uint16_t(b)));
    return t;
  }();
  const double a = std::fabs(x);
  if (a >= 65520.0) return std::copysign(INFINITY, x);
  const size_t hi = size_t(std::lower_bound(table.begin(), table.end(), a) - table.begin());
  if (hi < table.size() && table[hi] == a) return std::copysign(a, x);
  const size_t lo = hi - 1;  // a > 0 = table[0], so hi >= 1
  const double up = hi < table.size() ? table[hi] : 65536.0;
  const double dl = a - table[lo], du = up - a;
  size_t pick = dl < du ? lo : du < dl ? hi : (lo % 2 == 0 ? lo : hi);
  if (pick >= table.size()) return std::copysign(INFINITY, x);
  return std::copysign(table[pick], x);
}

}  // namespace test
