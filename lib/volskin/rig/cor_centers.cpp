#include "rig/cor_centers.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <unordered_map>

#include "rig/skinning.h"
#include "volskin/errors.h"
#include "volskin/math.h"

namespace volskin {
namespace {

// The entries of all pair buckets, as a structure of arrays: the similarity
// loop reads them in order and the compiler vectorises it.
struct Entries {
  std::vector<double> wj, wk;      // the sub-triangle's weights of the pair's two joints
  std::vector<double> f;           // wj * wk * area
  std::vector<double> fx, fy, fz;  // f * centroid
  void resize(size_t n) {
    for (auto* v : {&wj, &wk, &f, &fx, &fy, &fz}) v->assign(n, 0.0);
  }
};

// e^-x for 0 <= x <= 708, within 3 ulp: Cody-Waite reduction x = n ln2 - r, a
// degree 12 Taylor polynomial on |r| <= ln2 / 2 (evaluated in a few
// independent parts), the exponent set directly. Branch-free, so that the loop
// over a bucket vectorises (a call to std::exp does not), and the same bits on
// every platform. Here x = d^2 / sigma^2 with |d| <= 1, so sigma >= 0.038
// keeps x in range (the default 0.1 gives x <= 100); smaller sigmas use std::exp.
inline double exp_neg(double x) {
  const double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const double t = -x * 1.4426950408889634 + kRound;
  const double n = t - kRound;
  const double r = (-x - n * 6.93147180369123816490e-01) - n * 1.90821492927058770002e-10;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double c0 = 1 + r, c1 = 0.5 + r * (1.0 / 6), c2 = 1.0 / 24 + r * (1.0 / 120);
  const double c3 = 1.0 / 720 + r * (1.0 / 5040), c4 = 1.0 / 40320 + r * (1.0 / 362880);
  const double c5 = 1.0 / 3628800 + r * (1.0 / 39916800), c6 = 1.0 / 479001600;
  const double p = (c0 + r2 * c1 + r4 * (c2 + r2 * c3)) + r8 * (c4 + r2 * c5 + r4 * c6);
  // 2^n from the low bits of t, which hold n as a two's-complement integer.
  const int64_t bits = __builtin_bit_cast(int64_t, t);
  return p * __builtin_bit_cast(double, (bits + 1023) << 52);
}

// Midpoint subdivision of a triangle with linearly interpolated weights halves
// every corner difference, for all four children alike: the recursion "until
// corner weights differ by less than eps" is a uniform split into 4^L.
int subdivision_level(double dmax, double eps) {
  int level = 0;
  double d = dmax;
  // At most 8 levels (65536 sub-triangles per triangle): bounds the cost of a
  // tiny eps; with eps = 0.1 and weights in [0, 1] the level is at most 4.
  while (!(d < eps) && level < 8) d *= 0.5, ++level;
  return level;
}

// Compact supports: the non-zero influences of each vertex, sorted by joint.
struct Supports {
  std::vector<uint32_t> begin, joint;
  std::vector<double> weight;
  uint32_t size(uint32_t v) const { return begin[size_t(v) + 1] - begin[v]; }
};

Supports make_supports(const Character& ch) {
  const uint32_t nv = ch.vertex_count();
  const size_t width = size_t(ch.influences_per_vertex);
  Supports s;
  s.begin.assign(size_t(nv) + 1, 0);
  s.joint.reserve(size_t(nv) * width);
  s.weight.reserve(size_t(nv) * width);
  for (uint32_t v = 0; v < nv; ++v) {
    for (size_t k = 0; k < width; ++k) {
      const double w = ch.influence_weights[size_t(v) * width + k];
      if (w > 0) s.joint.push_back(ch.influence_joints[size_t(v) * width + k]), s.weight.push_back(w);
    }
    s.begin[size_t(v) + 1] = uint32_t(s.joint.size());
  }
  return s;
}

uint64_t pair_key(uint32_t j, uint32_t k) { return (uint64_t(j) << 32) | k; }

double triangle_area(const Character& ch, uint32_t t) {
  const uint32_t* tri = ch.triangles.data() + size_t(t) * 3;
  const double* a = ch.rest_positions.data() + size_t(tri[0]) * 3;
  const double* b = ch.rest_positions.data() + size_t(tri[1]) * 3;
  const double* c = ch.rest_positions.data() + size_t(tri[2]) * 3;
  const Vec3 n = cross(Vec3{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, Vec3{c[0] - a[0], c[1] - a[1], c[2] - a[2]});
  return 0.5 * std::sqrt(dot(n, n));
}

// Per triangle: the union of its corners' supports with each corner's weights.
struct TriangleUnion {
  std::vector<uint32_t> joints;
  std::vector<double> w[3];

  void build(const Character& ch, const Supports& s, uint32_t t) {
    joints.clear();
    const uint32_t* tri = ch.triangles.data() + size_t(t) * 3;
    for (int c = 0; c < 3; ++c)
      for (uint32_t i = s.begin[tri[c]]; i < s.begin[size_t(tri[c]) + 1]; ++i) joints.push_back(s.joint[i]);
    std::sort(joints.begin(), joints.end());
    joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
    for (int c = 0; c < 3; ++c) {
      w[c].assign(joints.size(), 0.0);
      for (uint32_t i = s.begin[tri[c]]; i < s.begin[size_t(tri[c]) + 1]; ++i) {
        const size_t at = size_t(std::lower_bound(joints.begin(), joints.end(), s.joint[i]) - joints.begin());
        w[c][at] = s.weight[i];
      }
    }
  }
  int level(double eps) const {
    double dmax = 0;
    for (size_t u = 0; u < joints.size(); ++u)
      dmax = std::max({dmax, std::abs(w[0][u] - w[1][u]), std::abs(w[1][u] - w[2][u]), std::abs(w[0][u] - w[2][u])});
    return subdivision_level(dmax, eps);
  }
};

// The sub-triangle entries of every joint pair met in some triangle's support.
struct PairBuckets {
  std::unordered_map<uint64_t, uint32_t> id;  // pairs numbered in triangle order
  std::vector<size_t> begin;                  // pair p's entries: [begin[p], begin[p + 1])
  Entries entries;
};

// Pass 1: numbers the pairs and counts their entries; returns each triangle's
// subdivision level (-1: it contributes to no pair).
std::vector<int> count_pairs(const Character& ch, const Supports& s, double eps, PairBuckets& b) {
  const uint32_t nt = ch.triangle_count();
  std::vector<int> tri_level(nt, -1);
  std::vector<size_t> count;
  TriangleUnion un;
  for (uint32_t t = 0; t < nt; ++t) {
    un.build(ch, s, t);
    if (un.joints.size() < 2 || !(triangle_area(ch, t) > 0)) continue;
    const int level = un.level(eps);
    tri_level[t] = level;
    const size_t sub = size_t(1) << (2 * level);
    for (size_t a = 0; a < un.joints.size(); ++a)
      for (size_t c = a + 1; c < un.joints.size(); ++c) {
        auto it = b.id.emplace(pair_key(un.joints[a], un.joints[c]), uint32_t(count.size())).first;
        if (it->second == count.size()) count.push_back(0);
        count[it->second] += sub;
      }
  }
  b.begin.assign(count.size() + 1, 0);
  for (size_t p = 0; p < count.size(); ++p) b.begin[p + 1] = b.begin[p] + count[p];
  return tri_level;
}

// Triangle t's 4^level sub-triangles into its pairs' buckets (`fill`: the next
// free entry of each pair). Sub-triangle centroids on the barycentric grid of
// step 1/n: upright ones at ((3i+1), (3j+1)) / 3n, inverted ones at
// ((3i+2), (3j+2)) / 3n.
void add_sub_triangles(const Character& ch, uint32_t t, int level, const TriangleUnion& un,
                       const std::vector<uint32_t>& tri_pairs, std::vector<size_t>& fill, Entries& entries,
                       std::vector<double>& wt) {
  const size_t m = un.joints.size();
  const uint32_t* tri = ch.triangles.data() + size_t(t) * 3;
  const double* pa = ch.rest_positions.data() + size_t(tri[0]) * 3;
  const double* pb = ch.rest_positions.data() + size_t(tri[1]) * 3;
  const double* pc = ch.rest_positions.data() + size_t(tri[2]) * 3;
  const int n = 1 << level;
  const double sub_area = triangle_area(ch, t) / double(n) / double(n);
  wt.resize(m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j)
      for (int inverted = 0; inverted < 2; ++inverted) {
        if (inverted && i + j + 1 >= n) continue;
        const double beta = double(3 * i + 1 + inverted) / (3.0 * n);
        const double gamma = double(3 * j + 1 + inverted) / (3.0 * n);
        const double alpha = 1 - beta - gamma;
        for (size_t u = 0; u < m; ++u) wt[u] = alpha * un.w[0][u] + beta * un.w[1][u] + gamma * un.w[2][u];
        const double c[3] = {alpha * pa[0] + beta * pb[0] + gamma * pc[0], alpha * pa[1] + beta * pb[1] + gamma * pc[1],
                             alpha * pa[2] + beta * pb[2] + gamma * pc[2]};
        size_t pi = 0;
        for (size_t a = 0; a < m; ++a)
          for (size_t b = a + 1; b < m; ++b, ++pi) {
            const size_t e = fill[tri_pairs[pi]]++;
            const double f = wt[a] * wt[b] * sub_area;
            entries.wj[e] = wt[a], entries.wk[e] = wt[b], entries.f[e] = f;
            entries.fx[e] = f * c[0], entries.fy[e] = f * c[1], entries.fz[e] = f * c[2];
          }
      }
}

// Pass 2: fills the buckets, in triangle order within each.
void fill_pairs(const Character& ch, const Supports& s, const std::vector<int>& tri_level, PairBuckets& b) {
  std::vector<size_t> fill(b.begin.begin(), b.begin.end() - 1);
  std::vector<uint32_t> tri_pairs;
  std::vector<double> wt;
  TriangleUnion un;
  for (uint32_t t = 0; t < ch.triangle_count(); ++t) {
    if (tri_level[t] < 0) continue;
    un.build(ch, s, t);
    const size_t m = un.joints.size();
    tri_pairs.clear();
    for (size_t a = 0; a < m; ++a)
      for (size_t c = a + 1; c < m; ++c) tri_pairs.push_back(b.id.at(pair_key(un.joints[a], un.joints[c])));
    add_sub_triangles(ch, t, tri_level[t], un, tri_pairs, fill, b.entries, wt);
  }
}

// Groups: vertices with two or more joints and identical (joint, weight) lists.
struct Groups {
  std::vector<uint32_t> order;  // the vertices, group by group
  std::vector<size_t> begin;    // group g: order[begin[g] .. begin[g + 1])
  size_t count() const { return begin.size() - 1; }
};

Groups make_groups(const Supports& s, uint32_t nv) {
  Groups g;
  for (uint32_t v = 0; v < nv; ++v)
    if (s.size(v) >= 2) g.order.push_back(v);
  auto same_weights = [&](uint32_t a, uint32_t b) {
    if (s.size(a) != s.size(b)) return false;
    for (uint32_t i = 0; i < s.size(a); ++i)
      if (s.joint[s.begin[a] + i] != s.joint[s.begin[b] + i] || s.weight[s.begin[a] + i] != s.weight[s.begin[b] + i])
        return false;
    return true;
  };
  // Lexicographic on (size, joints, weights), then vertex index: a total order,
  // so the grouping (and hence every sum) is the same on every run.
  std::sort(g.order.begin(), g.order.end(), [&](uint32_t a, uint32_t b) {
    const uint32_t na = s.size(a), nb = s.size(b);
    if (na != nb) return na < nb;
    for (uint32_t i = 0; i < na; ++i) {
      const uint32_t ja = s.joint[s.begin[a] + i], jb = s.joint[s.begin[b] + i];
      if (ja != jb) return ja < jb;
    }
    for (uint32_t i = 0; i < na; ++i) {
      const double wa = s.weight[s.begin[a] + i], wb = s.weight[s.begin[b] + i];
      if (wa != wb) return wa < wb;
    }
    return a < b;
  });
  for (size_t i = 0; i < g.order.size(); ++i)
    if (i == 0 || !same_weights(g.order[i - 1], g.order[i])) g.begin.push_back(i);
  g.begin.push_back(g.order.size());
  return g;
}

// The similarity-weighted sums of one bucket for weights (wj, wk): by chunks,
// the kernel values first (vectorised), then the sums in entry order.
void bucket_sums(const Entries& entries, size_t first, size_t end, double wj, double wk, double inv_s2, double* pn,
                 double& pd) {
  const bool fast_exp = inv_s2 <= 708;  // |d| <= 1, so exp_neg's argument stays in range
  double x[64];
  for (size_t e0 = first; e0 < end; e0 += 64) {
    const size_t m = std::min<size_t>(64, end - e0);
    const double* ej = entries.wj.data() + e0;
    const double* ek = entries.wk.data() + e0;
    if (fast_exp) {
      for (size_t e = 0; e < m; ++e) {
        const double d = wj * ek[e] - wk * ej[e];
        x[e] = exp_neg(d * d * inv_s2);
      }
    } else {
      for (size_t e = 0; e < m; ++e) {
        const double d = wj * ek[e] - wk * ej[e];
        x[e] = std::exp(-d * d * inv_s2);
      }
    }
    const double* f = entries.f.data() + e0;
    const double* fx = entries.fx.data() + e0;
    const double* fy = entries.fy.data() + e0;
    const double* fz = entries.fz.data() + e0;
    for (size_t e = 0; e < m; ++e) {
      pd += x[e] * f[e];
      pn[0] += x[e] * fx[e], pn[1] += x[e] * fy[e], pn[2] += x[e] * fz[e];
    }
  }
}

// Group g's centre into `centers` for each of its vertices.
void group_center(const Supports& s, const PairBuckets& b, const Groups& groups, size_t g, double inv_s2,
                  double* centers) {
  const uint32_t v = groups.order[groups.begin[g]];
  const uint32_t first = s.begin[v], n = s.size(v);
  double num[3] = {0, 0, 0}, den = 0;
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t c = a + 1; c < n; ++c) {
      const auto it = b.id.find(pair_key(s.joint[first + a], s.joint[first + c]));
      if (it == b.id.end()) continue;
      const double wj = s.weight[first + a], wk = s.weight[first + c];
      double pn[3] = {0, 0, 0}, pd = 0;
      bucket_sums(b.entries, b.begin[it->second], b.begin[size_t(it->second) + 1], wj, wk, inv_s2, pn, pd);
      const double f = wj * wk;
      den += f * pd;
      for (int k = 0; k < 3; ++k) num[k] += f * pn[k];
    }
  if (!(den > 0)) return;  // no triangle shares a pair: keep the rest positions
  for (size_t i = groups.begin[g]; i < groups.begin[g + 1]; ++i)
    for (int k = 0; k < 3; ++k) centers[size_t(groups.order[i]) * 3 + size_t(k)] = num[k] / den;
}

// The bind-space position of every flattened joint: its inverse bind matrix's
// inverse applied to the origin.
std::vector<Vec3> joint_bind_positions(const Character& ch) {
  std::vector<Vec3> pos(size_t(ch.joint_count), Vec3{0, 0, 0});
  for (const Skin& skin : ch.skins)
    for (size_t k = 0; k < skin.inverse_bind.size(); ++k) {
      Mat4 m;
      if (invert_affine(skin.inverse_bind[k], m)) pos[size_t(skin.joint_offset) + k] = {m[12], m[13], m[14]};
    }
  return pos;
}

// Each blended vertex's centre moved along its bone to the vertex's own level.
void slide_to_vertex_level(const Character& ch, std::vector<double>& centers) {
  const std::vector<Vec3> joints = joint_bind_positions(ch);
  const size_t width = size_t(ch.influences_per_vertex);
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const MainInfluences m = main_influences(ch, v);
    if (m.second == width) continue;
    const Vec3 a = joints[ch.influence_joints[size_t(v) * width + m.first]];
    const Vec3 axis = joints[ch.influence_joints[size_t(v) * width + m.second]] - a;
    const double len2 = dot(axis, axis);
    if (!(len2 > 0)) continue;
    double* c = centers.data() + size_t(v) * 3;
    const double* p = ch.rest_positions.data() + size_t(v) * 3;
    const double shift = dot(Vec3{p[0] - c[0], p[1] - c[1], p[2] - c[2]}, axis) / len2;
    for (int i = 0; i < 3; ++i) c[i] += shift * (i == 0 ? axis.x : i == 1 ? axis.y : axis.z);
  }
}

}  // namespace

CorCenters compute_cor_centers(const Character& ch, const SkinningOptions& options) {
  CorCenters out;
  out.centers = ch.rest_positions;
  const Supports s = make_supports(ch);
  PairBuckets b;
  const std::vector<int> tri_level = count_pairs(ch, s, options.cor_subdivision, b);
  // 48 bytes an entry: refuse what would not fit in memory (a tiny subdivision
  // threshold splits every blended triangle into up to 4^8 pieces).
  if (b.begin.back() > (size_t(1) << 27))
    throw InputError(ch.source, "cor_subdivision",
                     std::to_string(options.cor_subdivision) + " would make " + std::to_string(b.begin.back()) +
                         " sub-triangle entries (at most 134217728); use a larger threshold");
  b.entries.resize(b.begin.back());
  out.entries = b.begin.back();
  fill_pairs(ch, s, tri_level, b);
  const Groups groups = make_groups(s, ch.vertex_count());
  const size_t count = groups.count();
  out.groups = count;

  const double inv_s2 = 1 / (options.cor_sigma * options.cor_sigma);
  unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  const size_t chunk = 16;
  threads = unsigned(std::max<size_t>(1, std::min<size_t>(threads, (count + chunk - 1) / chunk)));
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (;;) {
      const size_t first = next.fetch_add(chunk);
      if (first >= count) return;
      for (size_t g = first; g < std::min(count, first + chunk); ++g) group_center(s, b, groups, g, inv_s2, out.centers.data());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (options.cor_slide) slide_to_vertex_level(ch, out.centers);
  return out;
}

}  // namespace volskin
