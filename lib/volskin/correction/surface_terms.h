// Per-frame surface quantities the normal-direction solvers share, over a
// part's active triangles (those with a free corner).
#pragma once

#include <cstddef>

#include "correction/corrector_impl.h"

namespace volskin {

/// Unit area-weighted normals of the part's free vertices in `n` (3 per
/// welded vertex; zeroed first on the touched vertices): every triangle around
/// a free vertex is active, so they are the full vertex normals.
void free_vertex_normals(const CorrectorPart& part, const double* welded, double* n);

/// The volume gradient 6 dV/dp of the touched vertices in `g` (3 per welded
/// vertex, zeroed first); returns `start` plus 6 x the active triangles' volume
/// about `origin` (summed onto `start`, in triangle order).
double gradient_and_volume6(const CorrectorPart& part, const double* welded, const double* origin, double* g,
                            double start);

/// 6 x the volume of the active triangles displaced by s * `d` (3 per welded
/// vertex, zero outside the free vertices) is c[0] + c[1] s + c[2] s^2 + c[3] s^3:
/// the determinant is trilinear in the corners. Fills c.
void volume6_polynomial(const CorrectorPart& part, const double* welded, const double* origin, const double* d,
                        double* c);

}  // namespace volskin
