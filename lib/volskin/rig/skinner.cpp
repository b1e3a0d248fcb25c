#include "rig/skinner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include "volskin/errors.h"
#include "rig/cor_centers.h"
#include "rig/skinning.h"

namespace volskin {

// ---------------------------------------------------------------------------
// Polar decomposition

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
          t[col * 3 + row] = x[row * 3] * a[col * 3] + x[row * 3 + 1] * a[col * 3 + 1] + x[row * 3 + 2] * a[col * 3 + 2];
      for (int row = 0; row < 3; ++row)
        for (int col = row; col < 3; ++col) s[col * 3 + row] = s[row * 3 + col] = 0.5 * (t[col * 3 + row] + t[row * 3 + col]);
      return true;
    }
  }
  return false;
}

}  // namespace

bool polar_decomposition(const double* a, double* r, double* s) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(a[i])) {
      for (int k = 0; k < 9; ++k) r[k] = (k % 4 == 0) ? 1 : 0, s[k] = 0;
      return false;
    }
  if (polar_newton(a, r, s)) return true;
  // One-sided Jacobi (Hestenes): rotate the columns of b = a v until they are
  // mutually orthogonal; then b = U diag(sigma), a = U diag(sigma) V^T. It
  // needs no inverse, so singular and reflected matrices go through unchanged.
  double b[3][3], v[3][3];
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) b[c][k] = a[c * 3 + k], v[c][k] = (c == k) ? 1 : 0;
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
      const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + (std::abs(zeta) < 1e150 ? std::sqrt(1 + zeta * zeta) : std::abs(zeta)));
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
  // Singular values in decreasing order, columns of v following.
  double sigma[3];
  int order[3] = {0, 1, 2};
  for (int c = 0; c < 3; ++c) sigma[c] = std::sqrt(b[c][0] * b[c][0] + b[c][1] * b[c][1] + b[c][2] * b[c][2]);
  std::sort(order, order + 3, [&](int x, int y) { return sigma[x] > sigma[y]; });
  double bs[3][3], vs[3][3], sg[3];
  for (int c = 0; c < 3; ++c) {
    sg[c] = sigma[order[c]];
    for (int k = 0; k < 3; ++k) bs[c][k] = b[order[c]][k], vs[c][k] = v[order[c]][k];
  }
  // det V = +1, so that det U = +1 below carries the sign of det a into sigma3.
  const Vec3 v0{vs[0][0], vs[0][1], vs[0][2]}, v1{vs[1][0], vs[1][1], vs[1][2]}, v2{vs[2][0], vs[2][1], vs[2][2]};
  if (dot(cross(v0, v1), v2) < 0)
    for (int k = 0; k < 3; ++k) vs[2][k] = -vs[2][k], bs[2][k] = -bs[2][k];
  if (!(sg[0] > 0)) {  // a = 0
    for (int k = 0; k < 9; ++k) r[k] = (k % 4 == 0) ? 1 : 0, s[k] = 0;
    return true;
  }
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
  // Signed: negative exactly when det a < 0 (the reflection goes into s along
  // the smallest singular direction, which makes r the rotation closest to a).
  sg[2] = dot(u2, Vec3{bs[2][0], bs[2][1], bs[2][2]});
  const Vec3 u[3] = {u0, u1, u2};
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

namespace {

// Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (column-major),
// by Shepperd's method: the largest of 4w^2, 4x^2, 4y^2, 4z^2 is the pivot.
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

// Two doubles in one register (a GCC/Clang vector extension: SSE2 on x86-64,
// NEON on arm64), for the per-joint blending; the compiler does not pair these
// accumulations by itself.
typedef double V2 __attribute__((vector_size(16)));
inline V2 load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }

// Flags in Skinner::main_ beside the main influence slot.
constexpr uint32_t kSingle = 0x80000000u;  // one joint, weight 1: M_j p
constexpr uint32_t kEmpty = 0x40000000u;   // no weight (with kSingle): the zero matrix, as LBS

// Bind position of local vertex `lv` of `inst` with its morph targets applied.
inline void morphed_position(const Instance& inst, const double* mw, uint32_t lv, const double* rest, double* p) {
  p[0] = rest[0], p[1] = rest[1], p[2] = rest[2];
  for (int t = 0; t < inst.morph_target_count; ++t) {
    if (mw[t] == 0) continue;
    const double* d = inst.morph_deltas.data() + (size_t(t) * inst.vertex_count + lv) * 3;
    p[0] += mw[t] * d[0];
    p[1] += mw[t] * d[1];
    p[2] += mw[t] * d[2];
  }
}

inline void apply_sym(const double* s, const double* p, double* o) {
  o[0] = s[0] * p[0] + s[3] * p[1] + s[4] * p[2];
  o[1] = s[3] * p[0] + s[1] * p[1] + s[5] * p[2];
  o[2] = s[4] * p[0] + s[5] * p[1] + s[2] * p[2];
}

}  // namespace

// ---------------------------------------------------------------------------
// Skinner

Skinner::Skinner(const Character& ch, const SkinningOptions& options) : ch_(ch), options_(options) {
  if (options_.method == SkinningMethod::Lbs) return;
  if (options_.method == SkinningMethod::Cor) {
    if (!(options_.cor_sigma > 0) || !std::isfinite(options_.cor_sigma))
      throw OptionError("skinning.cor_sigma", "must be a positive number");
    if (!(options_.cor_subdivision > 0) || !std::isfinite(options_.cor_subdivision))
      throw OptionError("skinning.cor_subdivision", "must be a positive number");
  }
  const size_t width = size_t(ch.influences_per_vertex);
  main_.resize(ch.vertex_count());
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const double* w = ch.influence_weights.data() + size_t(v) * width;
    uint32_t best = 0, used = 0;
    for (uint32_t k = 0; k < width; ++k) {
      used += w[k] != 0;
      if (w[k] > w[best]) best = k;
    }
    // No weight at all: only in hand-built characters (the loader refuses it).
    main_[v] = used == 0 ? kSingle | kEmpty : best | (used == 1 && w[best] == 1 ? kSingle : 0);
  }
  if (options_.method != SkinningMethod::Cor) return;
  const auto start = std::chrono::steady_clock::now();
  compute_centers();
  precompute_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Skinner::Workspace Skinner::make_workspace() const {
  Workspace ws;
  ws.joints.assign(size_t(ch_.joint_count) * Workspace::kStride, 0.0);
  ws.same_as.assign(size_t(ch_.joint_count), 0);
  return ws;
}

void Skinner::skin(const Pose& pose, Workspace& ws, double* out) const {
  if (options_.method == SkinningMethod::Lbs) {
    skin_positions(ch_, pose, out);
    return;
  }
  decompose(pose, ws);
  skin_decomposed(pose, ws, out);
}

void Skinner::decompose(const Pose& pose, Workspace& ws) const {
  for (int j = 0; j < ch_.joint_count; ++j) {
    const double* m = pose.joint_matrices.data() + size_t(j) * 12;
    double* rec = ws.joint(size_t(j));
    double r[9], s[9];
    polar_decomposition(m, r, s);
    double* q = rec + Workspace::kReal;
    rotation_to_quat(r, q);
    // Dual part 0.5 * (t, 0) * q: the rigid motion p -> R p + t.
    const double tx = m[9], ty = m[10], tz = m[11];
    double* d = rec + Workspace::kDual;
    d[0] = 0.5 * (q[3] * tx + ty * q[2] - tz * q[1]);
    d[1] = 0.5 * (q[3] * ty + tz * q[0] - tx * q[2]);
    d[2] = 0.5 * (q[3] * tz + tx * q[1] - ty * q[0]);
    d[3] = -0.5 * (tx * q[0] + ty * q[1] + tz * q[2]);
    double* st = rec + Workspace::kStretch;
    st[0] = s[0], st[1] = s[4], st[2] = s[8], st[3] = s[3], st[4] = s[6], st[5] = s[7], st[6] = 0, st[7] = 0;
    std::copy(m, m + 12, rec + Workspace::kMatrix);
    ws.same_as[size_t(j)] = uint32_t(j);
    for (int k = 0; k < j; ++k)
      if (std::memcmp(m, pose.joint_matrices.data() + size_t(k) * 12, 12 * sizeof(double)) == 0) {
        ws.same_as[size_t(j)] = ws.same_as[size_t(k)];
        break;
      }
  }
}

namespace {

// One blended vertex of DQS (Cor = false) or CoR (Cor = true): `p` its morphed
// bind position, `c` its centre of rotation (CoR), `main` its main influence slot.
template <bool Cor>
inline void blend_vertex(const double* records, const uint32_t* joints, const double* weights, size_t width,
                         size_t main, const double* p, const double* c, double* o) {
  using W = Skinner::Workspace;
  // The parts a vertex blends with the signed weight (quaternions) and with the
  // weight (stretch): contiguous in each joint record.
  constexpr size_t kSignedBegin = Cor ? W::kReal : W::kDual, kSigned = (W::kReal + 4 - kSignedBegin) / 2;
  // The main joint first (its sign is +), then the others; two doubles at a time.
  const double* rm = records + size_t(joints[main]) * W::kStride;
  const V2 qm0 = load2(rm + W::kReal), qm1 = load2(rm + W::kReal + 2);
  const double wm = weights[main];
  V2 as[kSigned], ap[3];
  for (size_t e = 0; e < kSigned; ++e) as[e] = wm * load2(rm + kSignedBegin + 2 * e);
  for (size_t e = 0; e < 3; ++e) ap[e] = wm * load2(rm + W::kStretch + 2 * e);
  // CoR: LBS(p*) = sum_j w_j (M_j p*), cheaper than blending M_j first; x
  // and y of each column in one register, z apart.
  V2 lxy = {0, 0};
  double lz = 0;
  auto add_lbs = [&](const double* m, double w) {
    lxy += w * (load2(m) * c[0] + load2(m + 3) * c[1] + load2(m + 6) * c[2] + load2(m + 9));
    lz += w * (m[2] * c[0] + m[5] * c[1] + m[8] * c[2] + m[11]);
  };
  if (Cor) add_lbs(rm + W::kMatrix, wm);
  for (size_t k = 0; k < width; ++k) {
    const double w = weights[k];
    if (w == 0 || k == main) continue;
    const double* rec = records + size_t(joints[k]) * W::kStride;
    // Antipodality: blend every rotation in the main joint's hemisphere.
    const V2 dq = load2(rec + W::kReal) * qm0 + load2(rec + W::kReal + 2) * qm1;
    const double sw = dq[0] + dq[1] < 0 ? -w : w;
    for (size_t e = 0; e < kSigned; ++e) as[e] += sw * load2(rec + kSignedBegin + 2 * e);
    for (size_t e = 0; e < 3; ++e) ap[e] += w * load2(rec + W::kStretch + 2 * e);
    if (Cor) add_lbs(rec + W::kMatrix, w);
  }
  double acc[W::kStretch + 6];
  for (size_t e = 0; e < kSigned; ++e) store2(acc + kSignedBegin + 2 * e, as[e]);
  for (size_t e = 0; e < 3; ++e) store2(acc + W::kStretch + 2 * e, ap[e]);
  const double* b0 = acc + W::kReal;
  const double* s = acc + W::kStretch;
  // b0 . qm >= w_main > 0, so b0 is never zero. With b0 = (u, w0) unnormalised
  // and f = 2 / |b0|^2, the rotation is R y = y + f (w0 u x y + u x (u x y)).
  const double f = 2 / (b0[0] * b0[0] + b0[1] * b0[1] + b0[2] * b0[2] + b0[3] * b0[3]);
  const Vec3 u{b0[0], b0[1], b0[2]};
  const double w0 = b0[3];
  if (Cor) {
    // v' = R_q S (v - p*) + LBS(p*).
    const double rel[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    double sp[3];
    apply_sym(s, rel, sp);
    const Vec3 y{sp[0], sp[1], sp[2]};
    const Vec3 uy = cross(u, y);
    const Vec3 ry = y + f * (w0 * uy + cross(u, uy));
    o[0] = ry.x + lxy[0];
    o[1] = ry.y + lxy[1];
    o[2] = ry.z + lz;
  } else {
    // v' = R (S v) + t with t = f (w0 ve - we u + u x ve) (Kavan et al.'s
    // form, which also drops the part of be not orthogonal to b0).
    const double* be = acc + W::kDual;
    double sp[3];
    apply_sym(s, p, sp);
    const Vec3 y{sp[0], sp[1], sp[2]}, ve{be[0], be[1], be[2]};
    const double we = be[3];
    const Vec3 e = cross(u, y) + ve;  // R y + t = y + f (w0 e + u x e - we u)
    const Vec3 r = y + f * (w0 * e + cross(u, e) - we * u);
    o[0] = r.x, o[1] = r.y, o[2] = r.z;
  }
}

inline void apply_affine(const double* m, const double* p, double* o) {
  o[0] = m[0] * p[0] + m[3] * p[1] + m[6] * p[2] + m[9];
  o[1] = m[1] * p[0] + m[4] * p[1] + m[7] * p[2] + m[10];
  o[2] = m[2] * p[0] + m[5] * p[1] + m[8] * p[2] + m[11];
}

// The per-vertex loop of DQS (Cor = false) or CoR (Cor = true); one
// instantiation each keeps the method test out of the inner loop.
template <bool Cor>
void skin_vertices(const Character& ch, const Pose& pose, const Skinner::Workspace& ws, const uint32_t* main_info,
                   const double* centers, double* out) {
  const size_t width = size_t(ch.influences_per_vertex);
  const double* records = ws.joints.data();
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    const double* mw = pose.morph_weights.data() + pose.morph_offset[i];
    for (uint32_t lv = 0; lv < inst.vertex_count; ++lv) {
      const uint32_t v = inst.first_vertex + lv;
      const uint32_t* joints = ch.influence_joints.data() + size_t(v) * width;
      const double* weights = ch.influence_weights.data() + size_t(v) * width;
      double p[3];
      morphed_position(inst, mw, lv, ch.rest_positions.data() + size_t(v) * 3, p);
      double* o = out + size_t(v) * 3;
      const uint32_t info = main_info[v];
      const size_t main = info & ~(kSingle | kEmpty);
      if (info & kSingle) {
        // One joint: every method is M_j p (the same arithmetic as LBS).
        if (info & kEmpty) o[0] = o[1] = o[2] = 0;
        else apply_affine(pose.joint_matrices.data() + size_t(joints[main]) * 12, p, o);
        continue;
      }
      bool rigid = true;
      for (size_t k = 0; k < width && rigid; ++k)
        rigid = weights[k] == 0 || ws.same_as[joints[k]] == ws.same_as[joints[main]];
      if (rigid) {
        // Its joints move as one: LBS's blend, bit for bit.
        double m[12];
        blended_matrix(ch, pose, v, m);
        apply_affine(m, p, o);
        continue;
      }
      blend_vertex<Cor>(records, joints, weights, width, main, p, Cor ? centers + size_t(v) * 3 : nullptr, o);
    }
  }
}

}  // namespace

void Skinner::skin_decomposed(const Pose& pose, const Workspace& ws, double* out) const {
  switch (options_.method) {
    case SkinningMethod::Lbs: skin_positions(ch_, pose, out); return;
    case SkinningMethod::Dqs: skin_vertices<false>(ch_, pose, ws, main_.data(), nullptr, out); return;
    case SkinningMethod::Cor: skin_vertices<true>(ch_, pose, ws, main_.data(), centers_.data(), out); return;
  }
}

void Skinner::compute_centers() {
  CorCenters c = compute_cor_centers(ch_, options_);
  centers_ = std::move(c.centers);
  center_groups_ = c.groups;
  center_entries_ = c.entries;
}

}  // namespace volskin
