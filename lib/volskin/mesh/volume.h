// Volume of closed triangle meshes by the divergence theorem,
// V = 1/6 sum p1 . (p2 x p3), on plain arrays (3 doubles per vertex, index triples).
#pragma once

#include <cstddef>
#include <cstdint>

namespace volskin {

/// p1 . (p2 x p3) = det[p1, p2, p3]: 6 x the signed volume of the tetrahedron
/// (origin, p1, p2, p3). The one spelling of the triple product in the library.
inline double triple_product(double ax, double ay, double az, double bx, double by, double bz, double cx, double cy,
                             double cz) {
  return ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
}

/// Signed volume of `count` triangles (index triples into `positions`, 3 doubles
/// per vertex). Coordinates are taken relative to the first vertex: the volume
/// of a closed mesh does not depend on the origin, and relative coordinates keep
/// full precision for a character far from the world origin.
double signed_volume(const uint32_t* triangles, size_t count, const double* positions);

/// 6 x the signed volume of the triangles with coordinates relative to
/// `origin` (3 doubles); for a closed mesh, any origin gives the same value.
double volume6_about(const uint32_t* triangles, size_t count, const double* positions, const double* origin);

}  // namespace volskin
