// Triangle pairs of a surface that cross each other (a limb through a limb,
// a fold through the skin): the shape measure behind `bake --quality`'s
// self_intersections column. Exact predicates (CGAL's Epick), boxes first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volskin {

/// Pairs of triangles of `tris` (welded triples, `count` of them) that
/// intersect with positions `pos` (3 doubles per welded id). Pairs sharing a
/// vertex are not counted (neighbours meet at their shared corner or edge by
/// construction), nor are degenerate triangles. Thread-safe.
size_t count_self_intersections(const uint32_t* tris, size_t count, const double* pos);

}  // namespace volskin
