// Virtual caps for nearly-closed parts (an open neck or wrist): each boundary
// loop is triangulated over its own vertices by CGAL's hole filling. The caps
// only enter volume computations; they are never written out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volskin {

/// Appends to `caps` triangles (index triples into `positions`, 3 doubles per
/// vertex) that close every boundary loop of `triangles` (`count` triples),
/// oriented so that the capped surface is consistently oriented. No vertex is
/// added. Returns false (and appends nothing) when a boundary is not a set of
/// simple loops (a pinched vertex) or CGAL cannot fill a loop.
bool cap_boundary_loops(const uint32_t* triangles, size_t count, const double* positions, std::vector<uint32_t>& caps);

}  // namespace volskin
