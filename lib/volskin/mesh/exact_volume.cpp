#include "mesh/exact_volume.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>

namespace volskin {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using FT = Kernel::FT;

struct ExactVolume::Impl {
  struct Part {
    Mesh mesh;
    std::vector<uint32_t> welded;       // mesh vertex i -> welded vertex id
    std::vector<uint32_t> soup;         // local triples, used when add_face refuses (pinched vertex)
    bool use_soup = false;
  };
  std::vector<Part> parts;
};

ExactVolume::ExactVolume(const Topology& topo) : impl_(new Impl) {
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    Impl::Part part;
    std::vector<uint32_t> local(topo.welded_count(), UINT32_MAX);
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = topo.component_vertices[c.first_vertex + k];
      local[w] = uint32_t(part.welded.size());
      part.welded.push_back(w);
      part.mesh.add_vertex(Point(topo.welded_rest[w * 3], topo.welded_rest[w * 3 + 1], topo.welded_rest[w * 3 + 2]));
    }
    const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
    for (uint32_t t = 0; t < c.triangle_count; ++t) {
      const uint32_t a = local[tris[t * 3]], b = local[tris[t * 3 + 1]], d = local[tris[t * 3 + 2]];
      part.soup.insert(part.soup.end(), {a, b, d});
      if (!part.use_soup &&
          part.mesh.add_face(Mesh::Vertex_index(a), Mesh::Vertex_index(b), Mesh::Vertex_index(d)) ==
              Mesh::null_face())
        part.use_soup = true;
    }
    if (!part.use_soup) part.soup.clear();
    impl_->parts.push_back(std::move(part));
  }
}

ExactVolume::~ExactVolume() = default;

double ExactVolume::compute(const double* welded, double* per_component) {
  FT total = 0;
  for (size_t i = 0; i < impl_->parts.size(); ++i) {
    Impl::Part& part = impl_->parts[i];
    for (size_t k = 0; k < part.welded.size(); ++k) {
      const double* p = welded + size_t(part.welded[k]) * 3;
      part.mesh.point(Mesh::Vertex_index(uint32_t(k))) = Point(p[0], p[1], p[2]);
    }
    FT v = 0;
    if (!part.use_soup) {
      v = CGAL::Polygon_mesh_processing::volume(part.mesh);
    } else {
      // The same sum PMP::volume does, over the triangles directly.
      const Point origin(0, 0, 0);
      for (size_t t = 0; t + 2 < part.soup.size(); t += 3) {
        v += CGAL::volume(origin, part.mesh.point(Mesh::Vertex_index(part.soup[t])),
                          part.mesh.point(Mesh::Vertex_index(part.soup[t + 1])),
                          part.mesh.point(Mesh::Vertex_index(part.soup[t + 2])));
        CGAL::exact(v);
      }
    }
    CGAL::exact(v);
    per_component[i] = CGAL::to_double(v.exact());
    total += v;
    CGAL::exact(total);
  }
  return CGAL::to_double(total.exact());
}

}  // namespace volskin
