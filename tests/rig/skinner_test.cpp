// Base skinning methods (rig/skinner.h): the polar decomposition, DQS against
// its closed form on two joints, every method reproducing M v for one joint
// (scale, reflection and singular matrices included), antipodality, CoR centres
// on a symmetric cylinder and its twist without candy wrapper, thread-count
// independence, and Lbs = skin_positions bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "rig/skinner.h"
#include "rig/skinning.h"

using namespace volskin;

namespace {

// One instance, `joints` joints (no nodes needed: the tests set the joint
// matrices directly), fixed-width influences as given.
Character make_character(std::vector<double> positions, std::vector<uint32_t> triangles, int joints, int width,
                         std::vector<uint32_t> influence_joints, std::vector<double> influence_weights) {
  Character ch;
  ch.source = "inline";
  ch.joint_count = joints;
  const uint32_t n = uint32_t(positions.size() / 3);
  Instance inst;
  inst.vertex_count = n;
  inst.triangle_count = uint32_t(triangles.size() / 3);
  ch.instances.push_back(inst);
  ch.rest_positions = std::move(positions);
  ch.rest_normals.assign(ch.rest_positions.size(), 0.0);
  ch.triangles = std::move(triangles);
  ch.influences_per_vertex = width;
  ch.influence_joints = std::move(influence_joints);
  ch.influence_weights = std::move(influence_weights);
  return ch;
}

// A pose holding only joint matrices (4x4 column-major, glTF) and morph weights.
Pose make_joint_pose(const Character& ch, const std::vector<Mat4>& matrices, std::vector<double> morph_weights = {}) {
  Pose pose;
  for (const Mat4& m : matrices)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) pose.joint_matrices.push_back(m[size_t(c * 4 + r)]);
  size_t offset = 0;
  for (const Instance& inst : ch.instances) {
    pose.morph_offset.push_back(offset);
    offset += size_t(inst.morph_target_count);
  }
  morph_weights.resize(offset, 0.0);
  pose.morph_weights = std::move(morph_weights);
  return pose;
}

Quat axis_angle(Vec3 axis, double angle) {
  const double n = std::sqrt(dot(axis, axis));
  const double s = std::sin(angle / 2) / n;
  return {axis.x * s, axis.y * s, axis.z * s, std::cos(angle / 2)};
}

std::vector<double> skin_with(const Character& ch, const Pose& pose, SkinningMethod method, unsigned threads = 0) {
  SkinningOptions o;
  o.method = method;
  o.threads = threads;
  const Skinner skinner(ch, o);
  Skinner::Workspace ws = skinner.make_workspace();
  std::vector<double> out(ch.rest_positions.size());
  skinner.skin(pose, ws, out.data());
  return out;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// 3x3 column-major helpers.
void mul3(const double* a, const double* b, double* c) {
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += a[k * 3 + row] * b[col * 3 + k];
      c[col * 3 + row] = s;
    }
}
double det33(const double* a) { return det3(a); }

}  // namespace

TEST_CASE("polar decomposition: a = r s with r a rotation, also for reflections and singular matrices") {
  std::vector<std::array<double, 9>> cases = {
      {1, 0, 0, 0, 1, 0, 0, 0, 1},
      {-1, 0, 0, 0, 2, 0, 0, 0, 3},     // reflection along x, the smallest singular value
      {1, 0, 0, 0, 2, 0, 0, 0, 0},      // rank 2
      {1, 2, 3, 2, 4, 6, -1, -2, -3},   // rank 1
      {0, 0, 0, 0, 0, 0, 0, 0, 0},      // zero
      {1, 0, 0, 0, 1, 0, 0, 0, 1e-13},  // nearly singular
      {0, 1, 0, -1, 0, 0, 0, 0, -1},    // rotation times a mirror
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 200; ++i) {
    std::array<double, 9> a;
    for (double& x : a) x = u(rng);
    cases.push_back(a);
  }
  for (size_t c = 0; c < cases.size(); ++c) {
    CAPTURE(c);
    const double* a = cases[c].data();
    double r[9], s[9], rs[9], rtr[9], rt[9];
    REQUIRE(polar_decomposition(a, r, s));
    mul3(r, s, rs);
    double scale = 1;
    for (int k = 0; k < 9; ++k) scale = std::max(scale, std::abs(a[k]));
    for (int k = 0; k < 9; ++k) CHECK(std::abs(rs[k] - a[k]) <= 1e-13 * scale);
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) {
        rt[col * 3 + row] = r[row * 3 + col];
        CHECK(s[col * 3 + row] == s[row * 3 + col]);
      }
    mul3(rt, r, rtr);
    for (int k = 0; k < 9; ++k) CHECK(std::abs(rtr[k] - (k % 4 == 0 ? 1 : 0)) <= 1e-14);
    CHECK(std::abs(det33(r) - 1) <= 1e-14);
    // s carries the sign of det a: positive definite (leading minors > 0) when det a > 0.
    const double da = det33(a);
    if (da > 1e-9) {
      CHECK(s[0] > 0);
      CHECK(s[0] * s[4] - s[1] * s[3] > 0);
      CHECK(det33(s) > 0);
    } else if (da < -1e-9) {
      CHECK(det33(s) < 0);
    }
  }
  // The reflection goes where the singular value is smallest: diag(-1, 2, 3) = I * diag(-1, 2, 3).
  double r[9], s[9];
  polar_decomposition(cases[1].data(), r, s);
  for (int k = 0; k < 9; ++k) {
    CHECK(std::abs(r[k] - (k % 4 == 0 ? 1 : 0)) <= 1e-15);
    CHECK(std::abs(s[k] - cases[1][size_t(k)]) <= 1e-15);
  }
  const double nan[9] = {NAN, 0, 0, 0, 1, 0, 0, 0, 1};
  CHECK_FALSE(polar_decomposition(nan, r, s));
}

TEST_CASE("DQS: a vertex weighted 1/2, 1/2 between a joint and its rotation lands on the arc") {
  const Vec3 axis{1, 2, 2};  // through the origin, |axis| = 3
  const Vec3 n = (1.0 / 3) * axis;
  // Three vertices at different heights and radii, all weighted (1/2, 1/2).
  const Character ch = make_character({2, 0, 0, 0, 1.5, -0.5, 0.3, -0.7, 1}, {0, 1, 2}, 2, 2, {0, 1, 0, 1, 0, 1},
                                      {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  for (double degrees : {30.0, 90.0, 150.0, 179.0}) {
    CAPTURE(degrees);
    const double theta = degrees * M_PI / 180;
    const Pose pose = make_joint_pose(ch, {identity4(), compose_trs({}, axis_angle(axis, theta), {1, 1, 1})});
    const auto dqs = skin_with(ch, pose, SkinningMethod::Dqs);
    const auto lbs = skin_with(ch, pose, SkinningMethod::Lbs);
    for (uint32_t v = 0; v < 3; ++v) {
      const Vec3 p{ch.rest_positions[v * 3], ch.rest_positions[v * 3 + 1], ch.rest_positions[v * 3 + 2]};
      const Vec3 perp = p - dot(p, n) * n;
      const double radius = std::sqrt(dot(perp, perp));
      const Vec3 q{dqs[v * 3], dqs[v * 3 + 1], dqs[v * 3 + 2]};
      const Vec3 qperp = q - dot(q, n) * n;
      CHECK(std::abs(dot(q, n) - dot(p, n)) <= 1e-12);                // height along the axis kept
      CHECK(std::abs(std::sqrt(dot(qperp, qperp)) - radius) <= 1e-12);  // on the arc
      // At angle theta / 2 from the rest position, turning the right way round the axis.
      const double angle = std::atan2(dot(cross(perp, qperp), n), dot(perp, qperp));
      CHECK(std::abs(angle - theta / 2) <= 1e-12);
      // LBS cuts the chord: radius cos(theta / 2).
      const Vec3 l{lbs[v * 3], lbs[v * 3 + 1], lbs[v * 3 + 2]};
      const Vec3 lperp = l - dot(l, n) * n;
      CHECK(std::abs(std::sqrt(dot(lperp, lperp)) - radius * std::cos(theta / 2)) <= 1e-12);
    }
  }
}

TEST_CASE("DQS and CoR reproduce M v for one joint: rotation, translation, non-uniform scale, morphs") {
  std::vector<double> pos;
  std::vector<uint32_t> tri;
  test::box(-1, -0.5, 0, 1, 0.5, 2, pos, tri);
  test::box(2, 0, 0, 3, 1, 1, pos, tri);
  const uint32_t n = uint32_t(pos.size() / 3);
  // Width 2: the first box bound to joint 0 alone (padded with weight 0), the
  // second to joints 1 and 2, which get the same matrix below (any blend of
  // equal matrices is that matrix, so it must reproduce M v too).
  std::vector<uint32_t> joints;
  std::vector<double> weights;
  for (uint32_t v = 0; v < n; ++v) {
    joints.insert(joints.end(), v < 8 ? std::initializer_list<uint32_t>{0, 0} : std::initializer_list<uint32_t>{1, 2});
    const double w = 0.2 + 0.07 * (v % 8);
    weights.insert(weights.end(), v < 8 ? std::initializer_list<double>{1, 0} : std::initializer_list<double>{w, 1 - w});
  }
  Character ch = make_character(pos, tri, 3, 2, joints, weights);
  // A morph target, applied in bind space before skinning.
  ch.instances[0].morph_target_count = 1;
  for (uint32_t v = 0; v < n; ++v)
    ch.instances[0].morph_deltas.insert(ch.instances[0].morph_deltas.end(), {0.1 * v, -0.05, 0.02 * (v % 3)});
  Mat4 ibm;
  REQUIRE(invert_affine(compose_trs({0.3, -0.2, 0.5}, axis_angle({0, 1, 1}, 0.4), {1, 1, 1}), ibm));

  struct Case {
    const char* name;
    Vec3 scale;
  };
  for (const Case& c : {Case{"non-uniform scale", {2, 0.5, 1.3}}, Case{"reflection", {-1, 2, 0.5}},
                        Case{"singular (scale 0)", {1, 0, 2}}, Case{"uniform scale", {0.7, 0.7, 0.7}}}) {
    CAPTURE(c.name);
    // Scale in the joint's frame, rotated by the inverse bind: a general stretch.
    const Mat4 m = multiply(compose_trs({1, -2, 0.5}, axis_angle({1, -1, 2}, 2.1), c.scale), ibm);
    const Pose pose = make_joint_pose(ch, {m, m, m}, {0.7});
    std::vector<double> lbs(pos.size());
    skin_positions(ch, pose, lbs.data());
    for (SkinningMethod method : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
      CAPTURE(int(method));
      CHECK(max_abs_diff(skin_with(ch, pose, method), lbs) <= 1e-12);
    }
  }
}

TEST_CASE("DQS and CoR: a joint's quaternion q and -q give the same result") {
  const Character ch = make_character({1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 2, 0, 2, 3}, 2, 2,
                                      {0, 1, 0, 1, 0, 1, 0, 1}, {0.3, 0.7, 0.5, 0.5, 0.7, 0.3, 0.9, 0.1});
  const Pose pose = make_joint_pose(ch, {compose_trs({0.1, 0.2, 0.3}, axis_angle({0, 0, 1}, 0.3), {1, 1, 1}),
                                         compose_trs({1, 0, 0}, axis_angle({1, 1, 0}, 2.5), {1.2, 1, 1})});
  for (SkinningMethod method : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
    CAPTURE(int(method));
    SkinningOptions o;
    o.method = method;
    const Skinner skinner(ch, o);
    Skinner::Workspace ws = skinner.make_workspace();
    std::vector<double> ref(12), flipped(12);
    skinner.skin(pose, ws, ref.data());
    for (int j = 0; j < 2; ++j) {
      CAPTURE(j);
      Skinner::Workspace w2 = ws;
      double* rec = w2.joint(size_t(j));
      for (size_t c = 0; c < 4; ++c) rec[Skinner::Workspace::kReal + c] *= -1, rec[Skinner::Workspace::kDual + c] *= -1;
      skinner.skin_decomposed(pose, w2, flipped.data());
      CHECK(max_abs_diff(flipped, ref) <= 1e-14);
    }
  }
}

namespace {

// An open tube along z, radius 1, z in [-1, 1]: `rings` rings of `segments`
// vertices, two joints (both rest at the origin), weights blended over
// z in [-0.5, 0.5] and mirror-symmetric: w(-z) = (w1(z), w0(z)) exactly.
Character tube(int rings, int segments) {
  std::vector<double> pos;
  std::vector<uint32_t> tri, joints;
  std::vector<double> weights;
  std::vector<double> z(static_cast<size_t>(rings)), w1(static_cast<size_t>(rings));
  for (int r = 0; r < rings; ++r) {
    const int m = rings - 1 - r;
    if (m < r) {  // mirror of an earlier ring
      z[size_t(r)] = -z[size_t(m)];
      w1[size_t(r)] = 1 - w1[size_t(m)];
      continue;
    }
    z[size_t(r)] = m == r ? 0.0 : -1 + 2.0 * r / (rings - 1);
    const double t = std::clamp(z[size_t(r)] + 0.5, 0.0, 1.0);
    w1[size_t(r)] = m == r ? 0.5 : t * t * (3 - 2 * t);
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      pos.insert(pos.end(), {std::cos(phi), std::sin(phi), z[size_t(r)]});
      joints.insert(joints.end(), {0, 1});
      weights.insert(weights.end(), {1 - w1[size_t(r)], w1[size_t(r)]});
    }
  auto id = [&](int r, int s) { return uint32_t(r * segments + s % segments); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      tri.insert(tri.end(), {id(r, s), id(r, s + 1), id(r + 1, s + 1), id(r, s), id(r + 1, s + 1), id(r + 1, s)});
  return make_character(pos, tri, 2, 2, joints, weights);
}

}  // namespace

TEST_CASE("CoR: centres on a symmetric tube, and a 180 degree twist keeps the waist") {
  const int rings = 41, segments = 24, mid = rings / 2;
  const Character ch = tube(rings, segments);
  SkinningOptions o;
  o.method = SkinningMethod::Cor;
  const Skinner skinner(ch, o);
  const auto& c = skinner.centers();
  REQUIRE(c.size() == ch.rest_positions.size());
  CHECK(skinner.center_groups() > 0);
  // Blended rings are 11..29 (z in (-0.5, 0.5)); only triangles carrying both
  // joints count, so every centre is a mean of points strictly inside that zone.
  double inner = 0, outer = 0, previous = -1e300;
  for (int r = 0; r < rings; ++r) {
    CAPTURE(r);
    const double z = ch.rest_positions[size_t(r * segments) * 3 + 2];
    const double w = ch.influence_weights[size_t(r * segments) * 2];
    for (int s = 0; s < segments; ++s) {
      const size_t v = size_t(r * segments + s);
      if (w == 0 || w == 1) {  // one joint: its own position
        CHECK(c[v * 3] == ch.rest_positions[v * 3]);
        CHECK(c[v * 3 + 2] == ch.rest_positions[v * 3 + 2]);
        continue;
      }
      // Rotational symmetry: on the axis. Mirror symmetry z -> -z (swapping the
      // joints): p*(-z) = -p*(z); on the middle ring, at its own height 0.
      CHECK(std::abs(c[v * 3]) <= 1e-12);
      CHECK(std::abs(c[v * 3 + 1]) <= 1e-12);
      const size_t mirror = size_t((rings - 1 - r) * segments + s);
      CHECK(std::abs(c[v * 3 + 2] + c[mirror * 3 + 2]) <= 1e-12);
      if (r == mid) CHECK(std::abs(c[v * 3 + 2]) <= 1e-12);
      CHECK(std::abs(c[v * 3 + 2]) < 0.5);
      (std::min(w, 1 - w) >= 0.2 ? inner : outer) = std::max(std::min(w, 1 - w) >= 0.2 ? inner : outer,
                                                               std::abs(c[v * 3 + 2] - z));
    }
    // Centres keep the order of their rings.
    if (w > 0 && w < 1) {
      CHECK(c[size_t(r * segments) * 3 + 2] > previous);
      previous = c[size_t(r * segments) * 3 + 2];
    }
  }
  // Off the middle the kernel also takes in neighbouring rings, unevenly (the
  // w_tj w_tk factor favours the middle), so p* is near, not at, the ring height.
  MESSAGE("CoR tube: largest |p*_z - z| where both weights >= 0.2: " << inner << ", elsewhere in the blend: " << outer
                                                                    << " (ring spacing " << 2.0 / (rings - 1) << ")");

  // Twist the upper joint by 180 degrees about the tube axis.
  const Pose pose = make_joint_pose(ch, {identity4(), compose_trs({}, axis_angle({0, 0, 1}, M_PI), {1, 1, 1})});
  const auto lbs = skin_with(ch, pose, SkinningMethod::Lbs);
  const auto dqs = skin_with(ch, pose, SkinningMethod::Dqs);
  Skinner::Workspace ws = skinner.make_workspace();
  std::vector<double> cor(ch.rest_positions.size());
  skinner.skin(pose, ws, cor.data());
  auto radius = [&](const std::vector<double>& x, size_t v) { return std::hypot(x[v * 3], x[v * 3 + 1]); };
  double cor_min = 1e300, cor_max = 0, cor_dz = 0;
  for (size_t v = 0; v < ch.vertex_count(); ++v) {
    cor_min = std::min(cor_min, radius(cor, v));
    cor_max = std::max(cor_max, radius(cor, v));
    cor_dz = std::max(cor_dz, std::abs(cor[v * 3 + 2] - ch.rest_positions[v * 3 + 2]));
  }
  const size_t waist = size_t(mid * segments);
  MESSAGE("180 degree twist, waist radius: LBS " << radius(lbs, waist) << ", DQS " << radius(dqs, waist) << ", CoR "
                                                 << radius(cor, waist) << "; CoR radii over the tube in [" << cor_min
                                                 << ", " << cor_max << "]");
  CHECK(radius(lbs, waist) <= 1e-12);  // the candy wrapper
  CHECK(std::abs(radius(dqs, waist) - 1) <= 1e-12);
  CHECK(std::abs(cor_min - 1) <= 1e-12);
  CHECK(std::abs(cor_max - 1) <= 1e-12);
  CHECK(cor_dz <= 1e-12);  // heights kept too
}

namespace {

// The CoR centre straight from its definition, O(vertices x triangles): dense
// weight vectors, recursive midpoint subdivision, the ordered-pair similarity.
void naive_centers(const Character& ch, double sigma, double eps, std::vector<double>& out) {
  const size_t nj = size_t(ch.joint_count), width = size_t(ch.influences_per_vertex);
  auto dense = [&](uint32_t v) {
    std::vector<double> w(nj, 0.0);
    for (size_t k = 0; k < width; ++k) w[ch.influence_joints[v * width + k]] += ch.influence_weights[v * width + k];
    return w;
  };
  struct Corner {
    Vec3 p;
    std::vector<double> w;
  };
  out = ch.rest_positions;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const std::vector<double> wi = dense(v);
    if (std::count_if(wi.begin(), wi.end(), [](double x) { return x > 0; }) < 2) continue;
    Vec3 num;
    double den = 0;
    std::function<void(const Corner&, const Corner&, const Corner&)> visit = [&](const Corner& a, const Corner& b,
                                                                                 const Corner& c) {
      double dmax = 0;
      for (size_t j = 0; j < nj; ++j)
        dmax = std::max({dmax, std::abs(a.w[j] - b.w[j]), std::abs(b.w[j] - c.w[j]), std::abs(a.w[j] - c.w[j])});
      if (!(dmax < eps)) {
        auto mid = [&](const Corner& x, const Corner& y) {
          Corner m{0.5 * (x.p + y.p), std::vector<double>(nj)};
          for (size_t j = 0; j < nj; ++j) m.w[j] = 0.5 * (x.w[j] + y.w[j]);
          return m;
        };
        const Corner ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
        visit(a, ab, ca), visit(ab, b, bc), visit(ca, bc, c), visit(ab, bc, ca);
        return;
      }
      const Vec3 n = cross(b.p - a.p, c.p - a.p);
      const double area = 0.5 * std::sqrt(dot(n, n));
      const Vec3 centroid = (1.0 / 3) * (a.p + b.p + c.p);
      double sim = 0;
      for (size_t j = 0; j < nj; ++j)
        for (size_t k = 0; k < nj; ++k) {
          if (j == k) continue;
          const double wtj = (a.w[j] + b.w[j] + c.w[j]) / 3, wtk = (a.w[k] + b.w[k] + c.w[k]) / 3;
          const double d = wi[j] * wtk - wi[k] * wtj;
          sim += wi[j] * wi[k] * wtj * wtk * std::exp(-d * d / (sigma * sigma));
        }
      num = num + (sim * area) * centroid;
      den += sim * area;
    };
    for (uint32_t t = 0; t < ch.triangle_count(); ++t) {
      Corner c[3];
      for (int k = 0; k < 3; ++k) {
        const uint32_t u = ch.triangles[t * 3 + size_t(k)];
        c[k] = {{ch.rest_positions[u * 3], ch.rest_positions[u * 3 + 1], ch.rest_positions[u * 3 + 2]}, dense(u)};
      }
      visit(c[0], c[1], c[2]);
    }
    if (den > 0) out[v * 3] = num.x / den, out[v * 3 + 1] = num.y / den, out[v * 3 + 2] = num.z / den;
  }
}

}  // namespace

TEST_CASE("CoR centres match the definition evaluated directly") {
  Character perturbed = tube(15, 8);
  for (uint32_t v = 0; v < perturbed.vertex_count(); ++v) {
    double& w0 = perturbed.influence_weights[size_t(v) * 2];
    if (w0 > 0 && w0 < 1) w0 = std::clamp(w0 + 0.05 * std::sin(3.0 * v), 0.001, 0.999);
    perturbed.influence_weights[size_t(v) * 2 + 1] = 1 - w0;
  }
  const Character creature = load_character(test::testdata("creature.gltf"));
  for (const Character* ch : std::initializer_list<const Character*>{&perturbed, &creature})
    for (const auto& [eps, sigma] : {std::pair{0.1, 0.1}, std::pair{0.03, 0.1}, std::pair{0.1, 0.03}}) {
      // (sigma 0.03 takes the std::exp path of the precompute, 0.1 its own exp.)
      CAPTURE(ch->source);
      CAPTURE(eps);
      CAPTURE(sigma);
      SkinningOptions o;
      o.method = SkinningMethod::Cor;
      o.cor_subdivision = eps;
      o.cor_sigma = sigma;
      o.cor_slide = false;  // Le & Hodgins' definition, which naive_centers evaluates
      const Skinner skinner(*ch, o);
      std::vector<double> ref;
      naive_centers(*ch, o.cor_sigma, eps, ref);
      double extent = 0, moved = 0;
      for (size_t i = 0; i < ref.size(); ++i) {
        extent = std::max(extent, std::abs(ref[i]));
        moved = std::max(moved, std::abs(ref[i] - ch->rest_positions[i]));
      }
      CHECK(moved > 1e-3 * extent);  // the centres are not just the rest positions
      CHECK(max_abs_diff(skinner.centers(), ref) <= 1e-12 * extent);
    }
}

TEST_CASE("CoR centres are bit-identical for any thread count") {
  // The tube with weights perturbed per vertex (every vertex its own group,
  // many more groups than one thread's chunk), and a loaded character.
  Character perturbed = tube(61, 32);
  for (uint32_t v = 0; v < perturbed.vertex_count(); ++v) {
    double& w0 = perturbed.influence_weights[size_t(v) * 2];
    if (w0 > 0 && w0 < 1) {
      w0 = std::clamp(w0 + 0.01 * std::sin(3.0 * v), 0.001, 0.999);
      perturbed.influence_weights[size_t(v) * 2 + 1] = 1 - w0;
    }
  }
  std::vector<const Character*> characters = {&perturbed};
  const Character creature = load_character(test::testdata("creature.gltf"));
  characters.push_back(&creature);
  Character cesium;
  if (test::shared_assets_available("CoR thread independence on CesiumMan")) {
    cesium = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
    characters.push_back(&cesium);
  }
  for (const Character* ch : characters) {
    CAPTURE(ch->source);
    SkinningOptions o;
    o.method = SkinningMethod::Cor;
    o.threads = 1;
    const Skinner one(*ch, o);
    o.threads = 3;
    const Skinner three(*ch, o);
    REQUIRE(one.centers().size() == three.centers().size());
    if (ch == &perturbed) CHECK(one.center_groups() > 16);
    CHECK(std::memcmp(one.centers().data(), three.centers().data(), one.centers().size() * sizeof(double)) == 0);
  }
}

TEST_CASE("Lbs is skin_positions bit for bit, DQS and CoR agree with it on singly bound vertices") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  REQUIRE(!ch.clips.empty());
  Pose pose = make_pose(ch);
  const Clip& clip = ch.clips[0];
  sample_clip(ch, &clip, clip.start + 0.37 * (clip.end - clip.start), pose);
  evaluate_skeleton(ch, pose);
  std::vector<double> ref(ch.rest_positions.size());
  skin_positions(ch, pose, ref.data());
  const auto lbs = skin_with(ch, pose, SkinningMethod::Lbs);
  CHECK(std::memcmp(lbs.data(), ref.data(), ref.size() * sizeof(double)) == 0);
  double extent = 0;
  for (double x : ref) extent = std::max(extent, std::abs(x));
  const size_t width = size_t(ch.influences_per_vertex);
  for (SkinningMethod method : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
    CAPTURE(int(method));
    const auto out = skin_with(ch, pose, method);
    size_t single = 0, blended_moved = 0;
    for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
      const double* w = ch.influence_weights.data() + v * width;
      const bool one = std::count_if(w, w + width, [](double x) { return x > 0; }) == 1;
      double d = 0;
      for (int k = 0; k < 3; ++k) {
        REQUIRE(std::isfinite(out[v * 3 + size_t(k)]));
        d = std::max(d, std::abs(out[v * 3 + size_t(k)] - ref[v * 3 + size_t(k)]));
      }
      if (one) {
        ++single;
        CHECK(d <= 1e-12 * std::max(1.0, extent));
      } else if (d > 1e-9 * extent) {
        ++blended_moved;
      }
    }
    MESSAGE("creature: " << single << " singly bound vertices, " << blended_moved
                         << " blended ones away from LBS (method " << int(method) << ")");
    CHECK(single > 0);
  }
}

TEST_CASE("Skinner refuses bad CoR options") {
  const Character ch = tube(5, 4);
  SkinningOptions o;
  o.method = SkinningMethod::Cor;
  o.cor_sigma = 0;
  CHECK_THROWS_AS(Skinner(ch, o), InputError);
  o.cor_sigma = 0.1;
  o.cor_subdivision = NAN;
  CHECK_THROWS_AS(Skinner(ch, o), InputError);
  // A threshold that would split every blended triangle 4^8 ways: refused
  // after counting, before anything is allocated.
  o.cor_subdivision = 1e-9;
  CHECK_THROWS_AS(Skinner(tube(101, 64), o), InputError);
}

TEST_CASE("A vertex without weights skins to the origin in every method, as in LBS") {
  // Only hand-built characters have one (the loader refuses it).
  const Character ch = make_character({1, 2, 3, 4, 5, 6, 7, 8, 9}, {0, 1, 2}, 2, 2, {0, 1, 0, 1, 0, 0},
                                      {0.5, 0.5, 0.3, 0.7, 0, 0});
  const Pose pose = make_joint_pose(ch, {compose_trs({1, 2, 3}, axis_angle({0, 0, 1}, 0.5), {1, 1, 1}),
                                         compose_trs({0, 1, 0}, axis_angle({1, 0, 0}, 0.5), {1, 1, 1})});
  const auto lbs = skin_with(ch, pose, SkinningMethod::Lbs);
  for (SkinningMethod method : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
    CAPTURE(int(method));
    const auto out = skin_with(ch, pose, method);
    for (int k = 6; k < 9; ++k) CHECK(out[size_t(k)] == lbs[size_t(k)]);
  }
}

TEST_CASE("CoR centres slid along the bone: only blended vertices' centres move, and some do") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  SkinningOptions o;
  o.method = SkinningMethod::Cor;
  o.cor_slide = false;
  const Skinner paper(ch, o);
  o.cor_slide = true;
  const Skinner slid(ch, o);
  REQUIRE(paper.centers().size() == slid.centers().size());
  const size_t width = size_t(ch.influences_per_vertex);
  size_t moved = 0, single_moved = 0;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const double* a = paper.centers().data() + size_t(v) * 3;
    const double* b = slid.centers().data() + size_t(v) * 3;
    const bool differs = a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
    double w_max = 0;
    for (size_t k = 0; k < width; ++k) w_max = std::max(w_max, ch.influence_weights[size_t(v) * width + k]);
    moved += differs;
    single_moved += differs && w_max == 1.0;
  }
  CHECK(moved > 0);
  CHECK(single_moved == 0);
}

