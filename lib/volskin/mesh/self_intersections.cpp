#include "mesh/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

namespace volskin {

using InexactKernel = CGAL::Exact_predicates_inexact_constructions_kernel;  // not Kernel: exact_volume.cpp's (exact)
                                                                            // shares its unity unit
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, size_t>;

namespace {

InexactKernel::Point_3 point(const double* pos, uint32_t i) {
  return {pos[size_t(i) * 3], pos[size_t(i) * 3 + 1], pos[size_t(i) * 3 + 2]};
}

bool share_vertex(const uint32_t* a, const uint32_t* b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j]) return true;
  return false;
}

}  // namespace

size_t count_self_intersections(const uint32_t* tris, size_t count, const double* pos) {
  std::vector<Box> boxes;
  std::vector<InexactKernel::Triangle_3> triangles;
  boxes.reserve(count);
  triangles.reserve(count);
  for (size_t t = 0; t < count; ++t) {
    const uint32_t* v = tris + t * 3;
    InexactKernel::Triangle_3 tri(point(pos, v[0]), point(pos, v[1]), point(pos, v[2]));
    triangles.push_back(tri);
    if (tri.is_degenerate()) continue;
    boxes.emplace_back(tri.bbox(), t);
  }
  size_t pairs = 0;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    const uint32_t* ta = tris + a.info() * 3;
    const uint32_t* tb = tris + b.info() * 3;
    if (share_vertex(ta, tb)) return;
    if (CGAL::do_intersect(triangles[a.info()], triangles[b.info()])) ++pairs;
  });
  return pairs;
}

}  // namespace volskin
