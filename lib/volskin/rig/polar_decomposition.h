// The 3x3 rotation arithmetic the base skinnings and the correction share:
// the polar decomposition of a joint's matrix and its rotation as a unit
// quaternion.
#pragma once

namespace volskin {

/// Polar decomposition of a 3x3 matrix `a` (column-major): a = r * s with `r` a
/// proper rotation (det +1) and `s` symmetric (both column-major 3x3): by
/// Higham's scaled Newton iteration where det a > 0 and a is well conditioned
/// (the usual case, several times faster), else from a one-sided Jacobi SVD
/// a = U diag(sigma) V^T.
///  - det a > 0: s is positive definite (the usual polar decomposition);
///  - det a < 0 (a reflection): r is the rotation closest to a and s carries the
///    reflection as a negative eigenvalue along its smallest singular direction;
///  - a singular or near-singular: r is still a rotation (completed by cross
///    products where singular vectors vanish) and s is positive semidefinite.
/// In every case r * s = a up to rounding. Returns false when a is not finite
/// (then r = I, s = 0).
bool polar_decomposition(const double* a, double* r, double* s);

/// Unit quaternion `q` (x, y, z, w), w >= 0, of the rotation matrix `m`
/// (column-major 3x3), by Shepperd's method.
void rotation_to_quat(const double* m, double* q);

}  // namespace volskin
