#include "volskin/mesh/exact_sum.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace volskin {

namespace {

constexpr uint64_t kMask32 = 0xffffffffu;

// x = (-1)^neg * m * 2^e with m < 2^53 (subnormals included); false for inf/NaN.
bool decompose(double x, uint64_t& m, int& e, bool& neg) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  neg = (bits >> 63) != 0;
  const int field = int((bits >> 52) & 0x7ff);
  m = bits & ((uint64_t(1) << 52) - 1);
  e = 0;
  if (field == 0x7ff) return false;
  if (field == 0) {
    e = -1074;
  } else {
    m |= uint64_t(1) << 52;
    e = field - 1075;
  }
  return true;
}

// 64 x 64 -> 128-bit product.
void mul64(uint64_t a, uint64_t b, uint64_t& lo, uint64_t& hi) {
#if defined(__SIZEOF_INT128__)
  const unsigned __int128 p = (unsigned __int128)a * b;
  lo = uint64_t(p);
  hi = uint64_t(p >> 64);
#else
  const uint64_t a0 = a & kMask32, a1 = a >> 32, b0 = b & kMask32, b1 = b >> 32;
  const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const uint64_t mid = (p00 >> 32) + (p01 & kMask32) + (p10 & kMask32);
  lo = (mid << 32) | (p00 & kMask32);
  hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
#endif
}

int top_bit(uint32_t d) {  // index of the highest set bit, d != 0
  int b = 31;
  while (!(d >> b)) --b;
  return b;
}

}  // namespace

void ExactSum::clear() {
  if (hi_ >= lo_) std::fill(chunk_ + lo_, chunk_ + hi_ + 1, int64_t(0));
  if (lo_ == kChunks && hi_ == -1) std::fill(chunk_, chunk_ + kChunks, int64_t(0));  // first use
  lo_ = kChunks;
  hi_ = -1;
  adds_until_normalize_ = 1 << 30;
  poisoned_ = false;
}

void ExactSum::add_digits(const uint32_t* d, int n, int lsb_exp, bool negative) {
  const long p = long(lsb_exp) - kLowExp;
  // The shifted number spans chunks i .. i + n; the last chunk stays free for
  // the carry out of the top one when normalising.
  if (p < 0 || p / kChunkBits + n > kChunks - 2) {
    poisoned_ = true;
    return;
  }
  const int i = int(p / kChunkBits), s = int(p % kChunkBits);
  uint64_t carry = 0;
  for (int j = 0; j < n; ++j) {
    const uint64_t v = uint64_t(d[j]) << s;
    const int64_t piece = int64_t((v & kMask32) | carry);
    chunk_[i + j] += negative ? -piece : piece;
    carry = v >> 32;
  }
  chunk_[i + n] += negative ? -int64_t(carry) : int64_t(carry);
  lo_ = std::min(lo_, i);
  hi_ = std::max(hi_, i + n);
  note_add();
}

void ExactSum::add_scaled(double x, int e) {
  uint64_t m;
  int ex;
  bool neg;
  if (!decompose(x, m, ex, neg)) {
    poisoned_ = true;
    return;
  }
  if (m == 0) return;
  const uint32_t d[2] = {uint32_t(m & kMask32), uint32_t(m >> 32)};
  add_digits(d, 2, ex + e, neg);
}

void ExactSum::add_int64_scaled(int64_t v, int e) {
  if (v == 0) return;
  const bool neg = v < 0;
  const uint64_t m = neg ? uint64_t(0) - uint64_t(v) : uint64_t(v);
  const uint32_t d[2] = {uint32_t(m & kMask32), uint32_t(m >> 32)};
  add_digits(d, 2, e, neg);
}

void ExactSum::add_product3(double a, double b, double c) {
  uint64_t ma, mb, mc;
  int ea, eb, ec;
  bool na, nb, nc;
  const bool finite = decompose(a, ma, ea, na) & decompose(b, mb, eb, nb) & decompose(c, mc, ec, nc);
  if (!finite) {
    poisoned_ = true;
    return;
  }
  if (ma == 0 || mb == 0 || mc == 0) return;
  uint64_t ab_lo, ab_hi, t0_lo, t0_hi, t1_lo, t1_hi;
  mul64(ma, mb, ab_lo, ab_hi);  // < 2^106
  mul64(ab_lo, mc, t0_lo, t0_hi);
  mul64(ab_hi, mc, t1_lo, t1_hi);
  const uint64_t w0 = t0_lo, w1 = t0_hi + t1_lo;
  const uint64_t w2 = t1_hi + (w1 < t0_hi ? 1 : 0);  // < 2^31: the product is below 2^159
  const uint32_t d[5] = {uint32_t(w0 & kMask32), uint32_t(w0 >> 32), uint32_t(w1 & kMask32), uint32_t(w1 >> 32),
                         uint32_t(w2)};
  add_digits(d, 5, ea + eb + ec, (na != nb) != nc);
}

void ExactSum::merge(const ExactSum& other) {
  if (other.poisoned_) poisoned_ = true;
  if (other.hi_ < other.lo_) return;
  ExactSum o = other;
  o.normalize();  // digits below 2^32: one more add each
  for (int i = o.lo_; i <= o.hi_; ++i) chunk_[i] += o.chunk_[i];
  lo_ = std::min(lo_, o.lo_);
  hi_ = std::max(hi_, o.hi_);
  note_add();
}

void ExactSum::normalize() {
  adds_until_normalize_ = 1 << 30;
  if (hi_ < lo_) return;
  // Digits lo_ .. hi_-1 into [0, 2^32), carries upward; the top one keeps
  // the sign. Carries never leave the array: adds stop two chunks short.
  int64_t carry = 0;
  for (int i = lo_; i < hi_; ++i) {
    const int64_t v = chunk_[i] + carry;
    carry = v >> 32;  // arithmetic shift: floor division by 2^32
    chunk_[i] = v & int64_t(kMask32);
  }
  chunk_[hi_] += carry;
  while (chunk_[hi_] >= int64_t(1) << 32 || chunk_[hi_] <= -(int64_t(1) << 32)) {
    const int64_t v = chunk_[hi_];
    chunk_[hi_] = v & int64_t(kMask32);
    chunk_[hi_ + 1] += v >> 32;
    ++hi_;
  }
  while (hi_ >= lo_ && chunk_[hi_] == 0) --hi_;
  while (lo_ <= hi_ && chunk_[lo_] == 0) ++lo_;
  if (hi_ < lo_) lo_ = kChunks, hi_ = -1;
}

int ExactSum::magnitude(uint32_t* digits, int* top) const {
  ExactSum s = *this;
  s.normalize();
  if (s.hi_ < s.lo_) return 0;
  int sign = 1;
  if (s.chunk_[s.hi_] < 0) {
    sign = -1;
    for (int i = s.lo_; i <= s.hi_; ++i) s.chunk_[i] = -s.chunk_[i];
    s.normalize();
  }
  std::fill(digits, digits + kChunks, 0u);
  for (int i = s.lo_; i <= s.hi_; ++i) digits[i] = uint32_t(s.chunk_[i]);
  *top = s.hi_;
  return sign;
}

int ExactSum::sign() const {
  if (poisoned_) return 0;
  ExactSum s = *this;
  s.normalize();
  if (s.hi_ < s.lo_) return 0;
  return s.chunk_[s.hi_] < 0 ? -1 : 1;
}

bool ExactSum::equals(const ExactSum& other) const {
  if (poisoned_ || other.poisoned_) return false;
  ExactSum a = *this, b = other;
  a.normalize();
  b.normalize();
  if (a.lo_ != b.lo_ || a.hi_ != b.hi_) return false;
  for (int i = a.lo_; i <= a.hi_; ++i)
    if (a.chunk_[i] != b.chunk_[i]) return false;
  return true;
}

// digits[0..top] is a magnitude (digits[top] != 0) in units of 2^lsb_exp;
// `sticky` says a nonzero part lies below digit 0. Rounds once.
double ExactSum::round_digits(const uint32_t* digits, int top, int sign, bool sticky, int lsb_exp, Rounding mode) {
  const int b = top_bit(digits[top]);
  const long msb_exp = long(lsb_exp) + long(top) * kChunkBits + b;
  // The 64 bits from the leading one down, and whether anything lies below.
  uint64_t w = 0;
  int have = 0;  // bits gathered into w
  int i = top;
  {
    const int n = b + 1;  // bits of the top digit
    w = uint64_t(digits[i]) << (64 - n);
    have = n;
  }
  for (--i; i >= 0 && have < 64; --i) {
    const uint64_t d = digits[i];
    const int take = std::min(32, 64 - have);
    w |= (d >> (32 - take)) << (64 - have - take);
    if (take < 32 && (d & ((uint64_t(1) << (32 - take)) - 1))) sticky = true;
    have += take;
  }
  for (; i >= 0 && !sticky; --i)
    if (digits[i]) sticky = true;

  if (msb_exp > 1023) return sign * std::numeric_limits<double>::infinity();
  const long lsb = std::max(msb_exp - 52, long(-1074));  // weight of the result's last bit
  const long drop = lsb - (msb_exp - 63);                 // bits of w below it (>= 11)
  uint64_t m, rem, half;
  if (drop >= 65) {  // below half the smallest subnormal
    m = 0, rem = 1, half = 2;
  } else if (drop == 64) {
    m = 0, rem = w, half = uint64_t(1) << 63;
  } else {
    m = w >> drop;
    rem = w & ((uint64_t(1) << drop) - 1);
    half = uint64_t(1) << (drop - 1);
  }
  if (mode == Rounding::NearestEven && (rem > half || (rem == half && (sticky || (m & 1))))) ++m;
  // m <= 2^53 and the result is representable, or overflows to inf in
  // NearestEven (exactly what correct rounding asks); ldexp is then exact.
  const double r = std::ldexp(double(m), int(lsb));
  return sign * r;
}

double ExactSum::round_to_double(Rounding mode) const {
  if (poisoned_) return std::numeric_limits<double>::quiet_NaN();
  uint32_t digits[kChunks];
  int top = 0;
  const int sign = magnitude(digits, &top);
  if (sign == 0) return 0.0;
  return round_digits(digits, top, sign, false, kLowExp, mode);
}

double ExactSum::round_div6(Rounding mode) const {
  if (poisoned_) return std::numeric_limits<double>::quiet_NaN();
  uint32_t digits[kChunks];
  int top = 0;
  const int sign = magnitude(digits, &top);
  if (sign == 0) return 0.0;
  // S / 6 = (S / 3) * 2^-1. Long division by 3, digit by digit from the top;
  // the result's last bit weighs at least 2^-1074, far above 2^kLowExp, so a
  // nonzero remainder only makes the discarded part nonzero (sticky).
  uint64_t r = 0;
  for (int i = top; i >= 0; --i) {
    const uint64_t cur = (r << 32) | digits[i];
    digits[i] = uint32_t(cur / 3);
    r = cur % 3;
  }
  while (top > 0 && digits[top] == 0) --top;
  if (digits[top] == 0) return sign * 0.0;  // |S| < 3 units: far below the smallest subnormal
  return round_digits(digits, top, sign, r != 0, kLowExp - 1, mode);
}

}  // namespace volskin
