// The per-vertex part of DQS and CoR (Skinner::skin_decomposed): each vertex
// blends its joints' decomposed records (rig/skinner.h, Skinner::Workspace).
#include <cstring>

#include "rig/skinner.h"
#include "rig/skinning.h"

namespace volskin {
namespace {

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

// The blended parts of one vertex of DQS (Cor = false) or CoR (Cor = true),
// in a joint record's layout: `acc` gets the signed-weight blend of the dual
// quaternion parts (from kDual, or kReal for CoR) and the weighted blend of
// the stretch (kStretch); CoR's LBS of the centre `c` goes to (lxy, lz).
template <bool Cor>
inline void blend_records(const double* records, const uint32_t* joints, const double* weights, size_t width,
                          size_t main, const double* c, double* acc, V2& lxy, double& lz) {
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
  for (size_t e = 0; e < kSigned; ++e) store2(acc + kSignedBegin + 2 * e, as[e]);
  for (size_t e = 0; e < 3; ++e) store2(acc + W::kStretch + 2 * e, ap[e]);
}

// One blended vertex of DQS (Cor = false) or CoR (Cor = true): `p` its morphed
// bind position, `c` its centre of rotation (CoR), `main` its main influence slot.
template <bool Cor>
inline void blend_vertex(const double* records, const uint32_t* joints, const double* weights, size_t width,
                         size_t main, const double* p, const double* c, double* o) {
  using W = Skinner::Workspace;
  V2 lxy = {0, 0};
  double lz = 0;
  double acc[W::kStretch + 6];
  blend_records<Cor>(records, joints, weights, width, main, c, acc, lxy, lz);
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
      const size_t main = info & ~(kSingleInfluence | kNoInfluence);
      if (info & kSingleInfluence) {
        // One joint: every method is M_j p (the same arithmetic as LBS).
        if (info & kNoInfluence)
          o[0] = o[1] = o[2] = 0;
        else
          apply_affine(pose.joint_matrices.data() + size_t(joints[main]) * 12, p, o);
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

}  // namespace volskin
