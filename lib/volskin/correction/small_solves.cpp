#include "correction/small_solves.h"

#include <algorithm>
#include <cmath>

namespace volskin {

// The root of c0 - target6 + c1 s + c2 s^2 + c3 s^3 nearest s0, by Newton steps.
double cubic_step(const double* c, double target6, double s0) {
  double s = s0;
  for (int it = 0; it < 50; ++it) {
    const double f = ((c[3] * s + c[2]) * s + c[1]) * s + c[0] - target6;
    const double df = (3 * c[3] * s + 2 * c[2]) * s + c[1];
    if (!(std::abs(df) > 0)) break;
    const double step = f / df;
    s -= step;
    if (!(std::abs(step) > 1e-16 * std::abs(s))) break;
  }
  return std::isfinite(s) ? s : s0;
}

// Solves the n x n system a x = b (a, b overwritten) by Gaussian elimination
// with complete pivoting, which reveals the rank: once no pivot is left above
// 1e-12 of the largest entry, the remaining unknowns are 0 (a region whose
// direction adds nothing new gets no multiplier). `order`: 2 n scratch.
void solve_dense(double* a, double* b, size_t n, double* x, uint32_t* order) {
  uint32_t* row = order;
  uint32_t* col = order + n;
  double largest = 0;
  for (size_t i = 0; i < n; ++i) {
    row[i] = col[i] = uint32_t(i);
    for (size_t j = 0; j < n; ++j) largest = std::max(largest, std::abs(a[i * n + j]));
  }
  auto at = [&](size_t i, size_t j) -> double& { return a[size_t(row[i]) * n + col[j]]; };
  size_t rank = 0;
  for (size_t k = 0; k < n; ++k, ++rank) {
    size_t p = k, q = k;
    for (size_t i = k; i < n; ++i)
      for (size_t j = k; j < n; ++j)
        if (std::abs(at(i, j)) > std::abs(at(p, q))) p = i, q = j;
    if (!(std::abs(at(p, q)) > 1e-12 * largest)) break;
    std::swap(row[k], row[p]);
    std::swap(col[k], col[q]);
    for (size_t i = k + 1; i < n; ++i) {
      const double f = at(i, k) / at(k, k);
      for (size_t j = k; j < n; ++j) at(i, j) -= f * at(k, j);
      b[row[i]] -= f * b[row[k]];
    }
  }
  for (size_t j = 0; j < n; ++j) x[j] = 0;
  for (size_t k = rank; k-- > 0;) {
    double v = b[row[k]];
    for (size_t j = k + 1; j < rank; ++j) v -= at(k, j) * x[col[j]];
    x[col[k]] = v / at(k, k);
  }
}

}  // namespace volskin
