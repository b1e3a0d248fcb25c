// The small dense solves of the smooth correction: the exact step's cubic
// and the regions' system of multipliers.
#pragma once

#include <cstddef>
#include <cstdint>

namespace volskin {

/// The root of c0 - target6 + c1 s + c2 s^2 + c3 s^3 nearest s0, by Newton
/// steps (s0 where they do not converge to a finite root).
double cubic_step(const double* c, double target6, double s0);

/// Solves the n x n system a x = b (a, b overwritten) by Gaussian elimination
/// with complete pivoting, which reveals the rank: once no pivot is left above
/// 1e-12 of the largest entry, the remaining unknowns are 0. `order`: 2 n scratch.
void solve_dense(double* a, double* b, size_t n, double* x, uint32_t* order);

}  // namespace volskin
