#include "rig/polar_decomposition.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volskin/math.h"

namespace volskin {
namespace {

// Higham's scaled Newton iteration X <- (g X + X^-T / g) / 2 (Frobenius
// scaling g), for det a > 0 and a well conditioned: a few iterations of about
// 80 flops, several times faster than the Jacobi SVD on the near-rotations
// skinning meets every frame. Returns false (leaving r, s alone) where it does
// not apply or does not converge; the SVD handles those.
bool polar_newton(const double* a, double* r, double* s) {
  double x[9], norm2 = 0;
  for (int k = 0; k < 9; ++k) x[k] = a[k], norm2 += a[k] * a[k];
  // Condition guard: det / (rms singular value)^3 is 1 for a scaled rotation.
  const double rms = std::sqrt(norm2 / 3);
  if (!(det3(a) > 1e-4 * rms * rms * rms)) return false;
  for (int it = 0; it < 40; ++it) {
    // Cofactors: x^-T = cof / det.
    double c[9];
    c[0] = x[4] * x[8] - x[5] * x[7], c[1] = x[5] * x[6] - x[3] * x[8], c[2] = x[3] * x[7] - x[4] * x[6];
    c[3] = x[2] * x[7] - x[1] * x[8], c[4] = x[0] * x[8] - x[2] * x[6], c[5] = x[1] * x[6] - x[0] * x[7];
    c[6] = x[1] * x[5] - x[2] * x[4], c[7] = x[2] * x[3] - x[0] * x[5], c[8] = x[0] * x[4] - x[1] * x[3];
    const double det = x[0] * c[0] + x[1] * c[1] + x[2] * c[2];
    if (!(det > 0)) return false;
    double nx = 0, nc = 0;
    for (int k = 0; k < 9; ++k) nx += x[k] * x[k], nc += c[k] * c[k];
    // g = sqrt(|x^-1|_F / |x|_F); unscaled once close, where g ~ 1 only adds rounding.
    double g = std::sqrt(std::sqrt(nc) / (det * std::sqrt(nx)));
    if (std::abs(g - 1) < 1e-3) g = 1;
    const double f0 = 0.5 * g, f1 = 0.5 / (g * det);
    double delta = 0;
    for (int k = 0; k < 9; ++k) {
      const double next = f0 * x[k] + f1 * c[k];
      delta += (next - x[k]) * (next - x[k]);
      x[k] = next;
    }
    if (delta <= 1e-30 * nx) {
      for (int k = 0; k < 9; ++k) r[k] = x[k];
      // s = r^T a, symmetrised (its skew part is rounding once r has converged).
      double t[9];
      for (int col = 0; col < 3; ++col)
        for (int row = 0; row < 3; ++row)
          t[col * 3 + row] =
              x[row * 3] * a[col * 3] + x[row * 3 + 1] * a[col * 3 + 1] + x[row * 3 + 2] * a[col * 3 + 2];
      for (int row = 0; row < 3; ++row)
        for (int col = row; col < 3; ++col)
          s[col * 3 + row] = s[row * 3 + col] = 0.5 * (t[col * 3 + row] + t[row * 3 + col]);
      return true;
    }
  }
  return false;
}

// One-sided Jacobi (Hestenes): rotates the columns of b = a v until they are
// mutually orthogonal; then b = U diag(sigma), a = U diag(sigma) V^T. It
// needs no inverse, so singular and reflected matrices go through unchanged.
void jacobi_orthogonalise(double b[3][3], double v[3][3]) {
  const double eps = std::numeric_limits<double>::epsilon();
  static const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int sweep = 0; sweep < 32; ++sweep) {
    bool rotated = false;
    for (const auto& pq : pairs) {
      double* bp = b[pq[0]];
      double* bq = b[pq[1]];
      const double alpha = bp[0] * bp[0] + bp[1] * bp[1] + bp[2] * bp[2];
      const double beta = bq[0] * bq[0] + bq[1] * bq[1] + bq[2] * bq[2];
      const double gamma = bp[0] * bq[0] + bp[1] * bq[1] + bp[2] * bq[2];
      if (!(std::abs(gamma) > eps * std::sqrt(alpha * beta))) continue;
      rotated = true;
      const double zeta = (beta - alpha) / (2 * gamma);
      const double t = std::copysign(1.0, zeta) /
                       (std::abs(zeta) + (std::abs(zeta) < 1e150 ? std::sqrt(1 + zeta * zeta) : std::abs(zeta)));
      const double cs = 1 / std::sqrt(1 + t * t), sn = cs * t;
      for (int k = 0; k < 3; ++k) {
        const double x = bp[k], y = bq[k];
        bp[k] = cs * x - sn * y;
        bq[k] = sn * x + cs * y;
        const double vx = v[pq[0]][k], vy = v[pq[1]][k];
        v[pq[0]][k] = cs * vx - sn * vy;
        v[pq[1]][k] = sn * vx + cs * vy;
      }
    }
    if (!rotated) break;
  }
}

// From the orthogonal columns b = a v: the singular values `sg` in decreasing
// order (the last signed, negative exactly when det a < 0: the reflection goes
// into s along the smallest singular direction, which makes r the rotation
// closest to a), U's columns `u` (det U = +1) and V's columns `vs` (det V =
// +1). False when a = 0.
bool ordered_svd(const double b[3][3], const double v[3][3], Vec3 u[3], double vs[3][3], double sg[3]) {
  double sigma[3];
  int order[3] = {0, 1, 2};
  for (int c = 0; c < 3; ++c) sigma[c] = std::sqrt(b[c][0] * b[c][0] + b[c][1] * b[c][1] + b[c][2] * b[c][2]);
  std::sort(order, order + 3, [&](int x, int y) { return sigma[x] > sigma[y]; });
  double bs[3][3];
  for (int c = 0; c < 3; ++c) {
    sg[c] = sigma[order[c]];
    for (int k = 0; k < 3; ++k) bs[c][k] = b[order[c]][k], vs[c][k] = v[order[c]][k];
  }
  // det V = +1, so that det U = +1 below carries the sign of det a into sigma3.
  const Vec3 v0{vs[0][0], vs[0][1], vs[0][2]}, v1{vs[1][0], vs[1][1], vs[1][2]}, v2{vs[2][0], vs[2][1], vs[2][2]};
  if (dot(cross(v0, v1), v2) < 0)
    for (int k = 0; k < 3; ++k) vs[2][k] = -vs[2][k], bs[2][k] = -bs[2][k];
  if (!(sg[0] > 0)) return false;
  Vec3 u0 = (1 / sg[0]) * Vec3{bs[0][0], bs[0][1], bs[0][2]};
  Vec3 u1;
  if (sg[1] > 0) {
    u1 = (1 / sg[1]) * Vec3{bs[1][0], bs[1][1], bs[1][2]};
  } else {  // rank 1: any direction orthogonal to u0
    const Vec3 axis = std::abs(u0.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u1 = cross(u0, axis);
  }
  // Re-orthogonalise (changes u1 by rounding only) so that U is orthonormal.
  u1 = u1 - dot(u0, u1) * u0;
  u1 = (1 / std::sqrt(dot(u1, u1))) * u1;
  const Vec3 u2 = cross(u0, u1);
  sg[2] = dot(u2, Vec3{bs[2][0], bs[2][1], bs[2][2]});
  u[0] = u0, u[1] = u1, u[2] = u2;
  return true;
}

}  // namespace

bool polar_decomposition(const double* a, double* r, double* s) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(a[i])) {
      for (int k = 0; k < 9; ++k) r[k] = (k % 4 == 0) ? 1 : 0, s[k] = 0;
      return false;
    }
  if (polar_newton(a, r, s)) return true;
  double b[3][3], v[3][3];
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) b[c][k] = a[c * 3 + k], v[c][k] = (c == k) ? 1 : 0;
  jacobi_orthogonalise(b, v);
  Vec3 u[3];
  double vs[3][3], sg[3];
  if (!ordered_svd(b, v, u, vs, sg)) {  // a = 0
    for (int k = 0; k < 9; ++k) r[k] = (k % 4 == 0) ? 1 : 0, s[k] = 0;
    return true;
  }
  // r = U V^T, s = V diag(sg) V^T (upper triangle computed, then mirrored).
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      double rr = 0;
      for (int i = 0; i < 3; ++i) rr += (row == 0 ? u[i].x : row == 1 ? u[i].y : u[i].z) * vs[i][col];
      r[col * 3 + row] = rr;
    }
  for (int row = 0; row < 3; ++row)
    for (int col = row; col < 3; ++col) {
      double ss = 0;
      for (int i = 0; i < 3; ++i) ss += sg[i] * vs[i][row] * vs[i][col];
      s[col * 3 + row] = ss;
      s[row * 3 + col] = ss;
    }
  return true;
}

// Shepperd's method: the largest of 4w^2, 4x^2, 4y^2, 4z^2 is the pivot.
void rotation_to_quat(const double* m, double* q) {
  const double r00 = m[0], r10 = m[1], r20 = m[2], r01 = m[3], r11 = m[4], r21 = m[5], r02 = m[6], r12 = m[7],
               r22 = m[8];
  const double tr = r00 + r11 + r22;
  double x, y, z, w;
  if (tr >= r00 && tr >= r11 && tr >= r22) {
    const double t = std::sqrt(std::max(0.0, 1 + tr)) * 2;  // 4w
    w = 0.25 * t, x = (r21 - r12) / t, y = (r02 - r20) / t, z = (r10 - r01) / t;
  } else if (r00 >= r11 && r00 >= r22) {
    const double t = std::sqrt(std::max(0.0, 1 + r00 - r11 - r22)) * 2;  // 4x
    x = 0.25 * t, w = (r21 - r12) / t, y = (r01 + r10) / t, z = (r02 + r20) / t;
  } else if (r11 >= r22) {
    const double t = std::sqrt(std::max(0.0, 1 + r11 - r00 - r22)) * 2;  // 4y
    y = 0.25 * t, w = (r02 - r20) / t, x = (r01 + r10) / t, z = (r12 + r21) / t;
  } else {
    const double t = std::sqrt(std::max(0.0, 1 + r22 - r00 - r11)) * 2;  // 4z
    z = 0.25 * t, w = (r10 - r01) / t, x = (r02 + r20) / t, y = (r12 + r21) / t;
  }
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  const double sign = w < 0 ? -1 : 1;
  q[0] = sign * x / n, q[1] = sign * y / n, q[2] = sign * z / n, q[3] = sign * w / n;
}

}  // namespace volskin
