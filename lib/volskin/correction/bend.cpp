#include "correction/bend.h"

#include <algorithm>
#include <map>

#include "correction/joint_regions.h"
#include "rig/skinner.h"

namespace volskin {
namespace {

constexpr double kFloor = 1e-4;  // 1 - cos(0.8 degrees): below it, every vertex counts alike

// 1 - cos of the angle between the rotations of two joints' skinning matrices.
double one_minus_cos(const Pose& pose, uint32_t a, uint32_t b) {
  if (a == b) return 0;
  double ra[9], rb[9], s[9];
  polar_decomposition(pose.joint_matrices.data() + size_t(a) * 12, ra, s);
  polar_decomposition(pose.joint_matrices.data() + size_t(b) * 12, rb, s);
  double trace = 0;  // trace(R_a^T R_b) = sum of the elementwise products
  for (int i = 0; i < 9; ++i) trace += ra[i] * rb[i];
  return std::clamp((3 - trace) / 2, 0.0, 2.0);
}

}  // namespace

BendPairs make_bend_pairs(const Character& ch, const Topology& topo, const SmoothSystem& sys) {
  BendPairs b;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> index;
  std::vector<uint32_t> free_index(topo.welded_count(), UINT32_MAX);
  for (size_t i = 0; i < sys.free().size(); ++i) {
    const uint32_t w = sys.free()[i];
    free_index[w] = uint32_t(i);
    const auto key = dominant_joints(ch, topo.representative[w]);
    const auto ins = index.emplace(key, uint32_t(b.pairs.size()));
    if (ins.second) b.pairs.push_back(key);
    b.pair_of.push_back(ins.first->second);
  }
  for (uint32_t w : sys.neighbours()) b.neighbour_free.push_back(free_index[w]);
  return b;
}

void bend_factors(const BendPairs& b, const SmoothSystem& sys, const Pose& pose, int iterations, double* beta,
                  double* pair_beta, double* tmp) {
  for (size_t p = 0; p < b.pairs.size(); ++p) pair_beta[p] = one_minus_cos(pose, b.pairs[p].first, b.pairs[p].second);
  const size_t nf = sys.free().size();
  for (size_t i = 0; i < nf; ++i) beta[i] = pair_beta[b.pair_of[i]] + kFloor;
  const std::vector<uint32_t>& start = sys.neighbour_start();
  for (int it = 0; it < iterations; ++it) {
    for (size_t i = 0; i < nf; ++i) {
      double sum = 0;
      uint32_t count = 0;
      for (uint32_t k = start[i]; k < start[i + 1]; ++k)
        if (b.neighbour_free[k] != UINT32_MAX) sum += beta[b.neighbour_free[k]], ++count;
      tmp[i] = count ? 0.5 * (beta[i] + sum / count) : beta[i];
    }
    std::copy(tmp, tmp + nf, beta);
  }
}

}  // namespace volskin
