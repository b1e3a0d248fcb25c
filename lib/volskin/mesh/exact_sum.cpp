#include "mesh/exact_sum.h"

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
  adds_ = 0;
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
  const bool fa = decompose(a, ma, ea, na), fb = decompose(b, mb, eb, nb), fc = decompose(c, mc, ec, nc);
  if (!(fa && fb && fc)) {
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
  if (adds_ + other.adds_ + 1 >= kMaxAdds) normalize();
  if (adds_ + other.adds_ + 1 < kMaxAdds) {
    // Both chunk bounds add up: (n1 + 1) 2^32 + (n2 + 1) 2^32.
    for (int i = other.lo_; i <= other.hi_; ++i) chunk_[i] += other.chunk_[i];
    adds_ += other.adds_ + 1;
  } else {
    ExactSum o = other;
    o.normalize();
    for (int i = o.lo_; i <= o.hi_; ++i) chunk_[i] += o.chunk_[i];
    adds_ += 1;
  }
  lo_ = std::min(lo_, other.lo_);
  hi_ = std::max(hi_, other.hi_);
}

namespace {

// Carries c[lo..hi] upward so that c[lo..hi-1] lie in [0, 2^32) and the top
// one holds the sign; trims zero chunks. c[hi + 1] must exist and be zero:
// adds stop two chunks short of the end, and a value below 2^3136 (2^64
// terms below 2^3072) never carries into the last chunk. Returns the sign.
int normalize_range(int64_t* c, int& lo, int& hi) {
  if (hi < lo) return 0;
  int64_t carry = 0;
  for (int i = lo; i < hi; ++i) {
    const int64_t v = c[i] + carry;
    carry = v >> 32;  // arithmetic shift: floor division by 2^32
    c[i] = v & int64_t(kMask32);
  }
  c[hi] += carry;
  while (c[hi] >= int64_t(1) << 32 || c[hi] <= -(int64_t(1) << 32)) {
    const int64_t v = c[hi];
    c[hi] = v & int64_t(kMask32);
    c[hi + 1] += v >> 32;
    ++hi;
  }
  while (hi >= lo && c[hi] == 0) --hi;
  while (lo <= hi && c[lo] == 0) ++lo;
  if (hi < lo) return 0;
  return c[hi] < 0 ? -1 : 1;
}

}  // namespace

void ExactSum::normalize() {
  adds_ = 0;
  if (hi_ < lo_) return;
  if (normalize_range(chunk_, lo_, hi_) == 0) lo_ = kChunks, hi_ = -1;
}

int ExactSum::digits_of(uint32_t* d, int* lo, int* top) const {
  if (poisoned_ || hi_ < lo_) return 0;
  int64_t c[kChunks];
  int l = lo_, h = hi_;
  std::copy(chunk_ + l, chunk_ + h + 1, c + l);
  c[h + 1] = 0;
  int sign = normalize_range(c, l, h);
  if (sign == 0) return 0;
  if (sign < 0) {
    for (int i = l; i <= h; ++i) c[i] = -c[i];
    c[h + 1] = 0;
    normalize_range(c, l, h);
  }
  for (int i = l; i <= h; ++i) d[i] = uint32_t(c[i]);
  *lo = l;
  *top = h;
  return sign;
}

int ExactSum::sign() const {
  uint32_t d[kChunks];
  int lo = 0, top = 0;
  return digits_of(d, &lo, &top);
}

bool ExactSum::equals(const ExactSum& other) const {
  if (poisoned_ || other.poisoned_) return false;
  uint32_t a[kChunks], b[kChunks];
  int alo = 0, atop = 0, blo = 0, btop = 0;
  const int sa = digits_of(a, &alo, &atop), sb = other.digits_of(b, &blo, &btop);
  if (sa != sb) return false;
  if (sa == 0) return true;
  if (alo != blo || atop != btop) return false;
  return std::equal(a + alo, a + atop + 1, b + blo);
}

// d[lo..top] is a magnitude (d[top] != 0) in units of 2^lsb_exp; `sticky`
// says a nonzero part lies below d[lo]. Rounds once.
double ExactSum::round_digits(const uint32_t* d, int lo, int top, int sign, bool sticky, int lsb_exp, Rounding mode) {
  const int b = top_bit(d[top]);
  const long msb_exp = long(lsb_exp) + long(top) * kChunkBits + b;
  // The 64 bits from the leading one down, and whether anything lies below.
  int have = b + 1;  // bits of the top digit
  uint64_t w = uint64_t(d[top]) << (64 - have);
  int i = top - 1;
  for (; i >= lo && have < 64; --i) {
    const uint64_t x = d[i];
    const int take = std::min(32, 64 - have);
    w |= (x >> (32 - take)) << (64 - have - take);
    if (take < 32 && (x & ((uint64_t(1) << (32 - take)) - 1))) sticky = true;
    have += take;
  }
  for (; i >= lo && !sticky; --i)
    if (d[i]) sticky = true;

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
  return sign * std::ldexp(double(m), int(lsb));
}

double ExactSum::round_to_double(Rounding mode) const {
  if (poisoned_) return std::numeric_limits<double>::quiet_NaN();
  uint32_t d[kChunks];
  int lo = 0, top = 0;
  const int sign = digits_of(d, &lo, &top);
  if (sign == 0) return 0.0;
  return round_digits(d, lo, top, sign, false, kLowExp, mode);
}

double ExactSum::round_div6(Rounding mode) const {
  if (poisoned_) return std::numeric_limits<double>::quiet_NaN();
  uint32_t d[kChunks];
  int lo = 0, top = 0;
  const int sign = digits_of(d, &lo, &top);
  if (sign == 0) return 0.0;
  // S / 6 = (S / 3) * 2^-1. Long division by 3 from the top digit, for five
  // quotient digits (at least 128 significant bits: more than rounding
  // needs), continuing into zero digits below `lo` when S has fewer; what is
  // left -- remainder and lower digits -- only says whether the discarded part
  // is nonzero (sticky). Five digits reach below 2^kLowExp + 32 only for
  // values far below the smallest subnormal.
  const int stop = std::max(0, top - 4);
  for (int i = stop; i < lo; ++i) d[i] = 0;
  uint64_t r = 0;
  for (int i = top; i >= stop; --i) {
    const uint64_t cur = (r << 32) | d[i];
    d[i] = uint32_t(cur / 3);
    r = cur % 3;
  }
  bool sticky = r != 0;
  for (int i = lo; i < stop && !sticky; ++i) sticky = d[i] != 0;  // digits never divided
  while (top > stop && d[top] == 0) --top;
  if (d[top] == 0) return sign * 0.0;  // |S| < 3 units: far below the smallest subnormal
  return round_digits(d, stop, top, sign, sticky, kLowExp - 1, mode);
}

}  // namespace volskin
