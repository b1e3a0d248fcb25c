// The rest-time precompute of CoR skinning (Le & Hodgins 2016): each vertex's
// optimized centre of rotation, from the rest mesh and the weights alone.
//
// p*_i = sum_t s(w_i, w_t) a_t c_t / sum_t s(w_i, w_t) a_t over the subdivided
// triangles t, with s(w_p, w_v) = sum_{j != k} w_pj w_pk w_vj w_vk
// exp(-(w_pj w_vk - w_pk w_vj)^2 / sigma^2). The ordered-pair sum is twice the
// unordered one; the factor cancels in the ratio and is left out.
//  - p* depends only on the weight vector: one centre per distinct vector.
//  - A term is non-zero only for pairs (j, k) in both supports: the sub-triangles
//    are bucketed by unordered joint pair, with w_tj w_tk a_t and w_tj w_tk a_t c_t
//    stored, and a vertex visits only the buckets of its own pairs.
//  - Groups are spread over threads; each group is summed by one thread in a
//    fixed order, so the result does not depend on the thread count.
#pragma once

#include <cstddef>
#include <vector>

#include "volskin/character.h"
#include "volskin/skinning.h"

namespace volskin {

struct CorCenters {
  std::vector<double> centers;  // 3 per vertex; a vertex with fewer than two joints keeps its rest position
  size_t groups = 0;            // distinct weight vectors with two or more joints
  size_t entries = 0;           // sub-triangle entries over all joint-pair buckets
};

/// Computes the centres with `options.cor_sigma`, `cor_subdivision` and
/// `threads`. Throws InputError when the subdivision would need more than
/// 2^27 entries (a tiny cor_subdivision).
CorCenters compute_cor_centers(const Character& ch, const SkinningOptions& options);

}  // namespace volskin
