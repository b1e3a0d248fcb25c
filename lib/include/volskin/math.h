// Small fixed-size maths in double precision: just what skinning needs.
// Matrices are 4x4 column-major, as glTF stores them (m[col*4 + row]).
#pragma once

#include <array>
#include <cmath>

namespace volskin {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Unit quaternion, glTF order (x, y, z, w).
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};

using Mat4 = std::array<double, 16>;

inline Mat4 identity4() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

inline Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  return r;
}

/// T * R * S, the glTF node transform.
inline Mat4 compose_trs(Vec3 t, Quat q, Vec3 s) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - z * w), r02 = 2 * (x * z + y * w);
  const double r10 = 2 * (x * y + z * w), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - x * w);
  const double r20 = 2 * (x * z - y * w), r21 = 2 * (y * z + x * w), r22 = 1 - 2 * (x * x + y * y);
  return {r00 * s.x, r10 * s.x, r20 * s.x, 0,   //
          r01 * s.y, r11 * s.y, r21 * s.y, 0,   //
          r02 * s.z, r12 * s.z, r22 * s.z, 0,   //
          t.x,       t.y,       t.z,       1};
}

inline double det3(const double* a /* 3x4 affine, column-major: a[c*3+r] */) {
  return a[0] * (a[4] * a[8] - a[7] * a[5]) - a[3] * (a[1] * a[8] - a[7] * a[2]) +
         a[6] * (a[1] * a[5] - a[4] * a[2]);
}

/// Determinant of a general 4x4 matrix.
inline double det4(const Mat4& m) {
  auto e = [&](int r, int c) { return m[c * 4 + r]; };
  double d = 0;
  for (int c = 0; c < 4; ++c) {
    // Cofactor expansion along row 0.
    double minor[9];
    int k = 0;
    for (int cc = 0; cc < 4; ++cc) {
      if (cc == c) continue;
      for (int r = 1; r < 4; ++r) minor[k++] = e(r, cc);
    }
    const double m3 = minor[0] * (minor[4] * minor[8] - minor[7] * minor[5]) -
                      minor[3] * (minor[1] * minor[8] - minor[7] * minor[2]) +
                      minor[6] * (minor[1] * minor[5] - minor[4] * minor[2]);
    d += ((c % 2) ? -1.0 : 1.0) * e(0, c) * m3;
  }
  return d;
}

/// Inverse of an affine 4x4 (bottom row 0 0 0 1). Returns false if singular.
inline bool invert_affine(const Mat4& m, Mat4& out) {
  const double a00 = m[0], a10 = m[1], a20 = m[2];
  const double a01 = m[4], a11 = m[5], a21 = m[6];
  const double a02 = m[8], a12 = m[9], a22 = m[10];
  const double c00 = a11 * a22 - a12 * a21, c01 = a02 * a21 - a01 * a22, c02 = a01 * a12 - a02 * a11;
  const double c10 = a12 * a20 - a10 * a22, c11 = a00 * a22 - a02 * a20, c12 = a02 * a10 - a00 * a12;
  const double c20 = a10 * a21 - a11 * a20, c21 = a01 * a20 - a00 * a21, c22 = a00 * a11 - a01 * a10;
  const double det = a00 * c00 + a01 * c10 + a02 * c20;
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  const double inv = 1.0 / det;
  const double i00 = c00 * inv, i01 = c01 * inv, i02 = c02 * inv;
  const double i10 = c10 * inv, i11 = c11 * inv, i12 = c12 * inv;
  const double i20 = c20 * inv, i21 = c21 * inv, i22 = c22 * inv;
  const double tx = m[12], ty = m[13], tz = m[14];
  out = {i00, i10, i20, 0, i01, i11, i21, 0, i02, i12, i22, 0,
         -(i00 * tx + i01 * ty + i02 * tz), -(i10 * tx + i11 * ty + i12 * tz),
         -(i20 * tx + i21 * ty + i22 * tz), 1};
  return true;
}

inline Quat normalized(Quat q) {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!(n > 0)) return {};
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}

}  // namespace volskin
