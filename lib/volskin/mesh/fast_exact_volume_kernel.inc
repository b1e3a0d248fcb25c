// The binned kernel of fast_exact_volume.cpp, included once per instruction set
// inside a namespace that defines `V` (vector type T, lane count L and the
// operations below) -- so that each copy is compiled for its own target.
//
// A block of triangles, coordinates scaled by 2^-E into (-1, 1): every triple
// product a*b*c is split exactly (fma) into p + e1 + p2 + e2, and each part runs
// down the two Fast2Sum bins of its class, A = 1.5*2^s + (exact multiple of
// 2^(s-52)). A deposit s = A + x, x -= s - A keeps A + x unchanged exactly and
// leaves in x only what lies below half of A's last bit; the second bin takes
// that. What is left after it is zero for every product not far below the
// largest (see the bin table in fast_exact_volume.cpp); otherwise the block is
// redone with those leftovers spilled into the exact accumulator.

// Fast2Sum into a bin: exact because |A| > 2^s >= |x|. The middle subtraction
// is off the accumulator's dependency chain; V may run it on the multiply-add
// units (sub_alt) to balance them with the adders.
#define VOLSKIN_DEPOSIT(A, x)       \
  do {                              \
    const T s_ = V::add(A, x);      \
    const T z_ = V::sub_alt(s_, A); \
    x = V::sub(x, z_);              \
    A = s_;                         \
  } while (0)

template <bool kCareful>
inline void product(T a, T b, T c, T* A, typename V::M& flag, ExactSum* spill, int spill_exp) {
  const T h = V::mul(a, b), l = V::fms(a, b, h);  // a b = h + l
  T p = V::mul(h, c), e1 = V::fms(h, c, p);       // h c = p + e1
  T p2 = V::mul(l, c), e2 = V::fms(l, c, p2);     // l c = p2 + e2
  VOLSKIN_DEPOSIT(A[0], p);  // |p| <= 1
  VOLSKIN_DEPOSIT(A[1], p);
  VOLSKIN_DEPOSIT(A[2], e1);  // |e1|, |p2| <= 2^-53
  VOLSKIN_DEPOSIT(A[2], p2);
  VOLSKIN_DEPOSIT(A[3], e1);
  VOLSKIN_DEPOSIT(A[3], p2);
  VOLSKIN_DEPOSIT(A[4], e2);  // |e2| <= 2^-106
  VOLSKIN_DEPOSIT(A[5], e2);
  if (kCareful) {
    V::spill(p, spill, spill_exp);
    V::spill(e1, spill, spill_exp);
    V::spill(p2, spill, spill_exp);
    V::spill(e2, spill, spill_exp);
  } else {
    flag = V::m_or3(flag, p, e1);
    flag = V::m_or3(flag, p2, e2);
  }
}

#undef VOLSKIN_DEPOSIT

/// 6 x the volume of triangles [0, n) (n <= kBlockVectors * L) with
/// coordinates scaled by `scale`, into the lane accumulators. Without
/// kCareful, returns false (and adds nothing) when some part reached below the
/// last bin of its class; with it, such leftovers go to `spill` times
/// 2^spill_exp.
template <bool kCareful>
bool run_block(const uint32_t* tris, size_t n, const double* pos, double scale, LaneAcc& acc, ExactSum* spill,
               int spill_exp) {
  T A[kBins];
  for (int k = 0; k < kBins; ++k) A[k] = V::set1(kSigma[k]);
  typename V::M flag = V::m_zero();
  const T sc = V::set1(scale);
  for (size_t t = 0; t < n; t += V::L) {
    T c[9];
    V::load9(tris + 3 * t, n - t < size_t(V::L) ? n - t : size_t(V::L), pos, c);
    for (int i = 0; i < 9; ++i) c[i] = V::mul(c[i], sc);  // exact: a power of two, no underflow
    const T x1 = c[0], y1 = c[1], z1 = c[2], x2 = c[3], y2 = c[4], z2 = c[5], x3 = c[6], y3 = c[7], z3 = c[8];
    // p1 . (p2 x p3) = x1 (y2 z3 - z2 y3) + y1 (z2 x3 - x2 z3) + z1 (x2 y3 - y2 x3)
    product<kCareful>(y2, z3, x1, A, flag, spill, spill_exp);
    product<kCareful>(z2, y3, V::neg(x1), A, flag, spill, spill_exp);
    product<kCareful>(z2, x3, y1, A, flag, spill, spill_exp);
    product<kCareful>(x2, z3, V::neg(y1), A, flag, spill, spill_exp);
    product<kCareful>(x2, y3, z1, A, flag, spill, spill_exp);
    product<kCareful>(y2, x3, V::neg(z1), A, flag, spill, spill_exp);
  }
  if (!kCareful && V::m_any(flag)) return false;
  for (int k = 0; k < kBins; ++k) V::flush(A[k], k, acc.v[k]);
  return true;
}

/// Largest |coordinate| and smallest nonzero |coordinate| of n doubles, as the
/// bit patterns of their absolute values (integer order = value order; a
/// non-finite value gives a maximum >= 0x7ff0000000000000).
inline void scan_doubles(const double* p, size_t n, uint64_t* max_bits, uint64_t* min_bits) {
  uint64_t mx = 0, mn = ~uint64_t(0);
  const size_t head = V::scan_block(p, n, &mx, &mn);
  for (size_t i = head; i < n; ++i) {
    uint64_t b;
    std::memcpy(&b, p + i, sizeof b);
    b &= ~(uint64_t(1) << 63);
    mx = b > mx ? b : mx;
    mn = b - 1 < mn - 1 ? b : mn;  // 0 - 1 wraps to the largest: zeros never win
  }
  *max_bits = mx;
  *min_bits = mn;
}

inline uint32_t max_index(const uint32_t* t, size_t n) {
  uint32_t m = 0;
  for (size_t i = 0; i < n; ++i) m = t[i] > m ? t[i] : m;
  return m;
}
