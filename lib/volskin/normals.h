// Per-frame vertex normals: area-weighted face normals summed over each normal
// group (copies of a welded vertex that the input gave the same normal).
#pragma once

#include <vector>

#include "volskin/character.h"
#include "volskin/topology.h"

namespace volskin {

/// `positions` and `normals`: 3 doubles per vertex; `scratch`: resized to 3 per
/// normal group on first use, reused afterwards. Unit normals; zero where every
/// adjacent triangle is degenerate.
void compute_normals(const Character& ch, const Topology& topo, const double* positions,
                     std::vector<double>& scratch, double* normals);

}  // namespace volskin
