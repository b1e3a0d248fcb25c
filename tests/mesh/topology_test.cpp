// Welding, components, closed/open classification.
#include <doctest/doctest.h>

#include "test_support.h"
#include "volskin/topology.h"

using namespace volskin;

namespace {
// A box whose faces each own their 4 corners (24 vertices), as glTF writes a
// cube with per-face normals or UVs.
void split_box(std::vector<double>& p, std::vector<uint32_t>& t) {
  std::vector<double> bp;
  std::vector<uint32_t> bt;
  test::box(0, 0, 0, 1, 1, 1, bp, bt);
  for (size_t i = 0; i < bt.size(); ++i) {
    t.push_back(uint32_t(p.size() / 3));
    p.insert(p.end(), bp.begin() + long(bt[i]) * 3, bp.begin() + long(bt[i]) * 3 + 3);
  }
}
}  // namespace

TEST_CASE("a seam-split box is open until welded, closed after") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  split_box(p, t);
  const Character ch = test::rigid_character(p, t);
  const Topology topo = build_topology(ch);
  CHECK(ch.vertex_count() == 36);
  CHECK(topo.welded_count() == 8);
  REQUIRE(topo.components.size() == 1);
  CHECK(topo.components[0].closed);
  CHECK(topo.components[0].rest_volume == 1.0);
  // Every copy maps to a representative with the same position.
  for (uint32_t v = 0; v < ch.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) CHECK(p[v * 3 + k] == topo.welded_rest[topo.weld[v] * 3 + k]);
}

TEST_CASE("two boxes are two closed components, a missing face makes one open") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  test::box(5, 0, 0, 6, 2, 1, p, t);
  t.resize(t.size() - 3);  // drop one triangle of the second box
  const Character ch = test::rigid_character(p, t);
  const Topology topo = build_topology(ch);
  REQUIRE(topo.components.size() == 2);
  CHECK(topo.components[0].closed);
  CHECK_FALSE(topo.components[1].closed);
  CHECK(topo.components[1].boundary_edges == 3);
  CHECK(topo.components[1].open_reason.find("3 boundary edges") != std::string::npos);
  CHECK(topo.closed_components == std::vector<uint32_t>{0});
}

TEST_CASE("one flipped triangle is reported as an orientation problem") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  std::swap(t[1], t[2]);
  const Topology topo = build_topology(test::rigid_character(p, t));
  REQUIRE(topo.components.size() == 1);
  CHECK_FALSE(topo.components[0].closed);
  CHECK(topo.components[0].misoriented_edges == 3);
}

TEST_CASE("a fin shared by three triangles is non-manifold") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  p.insert(p.end(), {0.5, 2, 0.5});
  t.insert(t.end(), {2, 3, 8});  // reuses the edge 2-3 of the top face
  const Topology topo = build_topology(test::rigid_character(p, t));
  REQUIRE(topo.components.size() == 1);
  CHECK(topo.components[0].nonmanifold_edges == 1);
  CHECK_FALSE(topo.components[0].closed);
}

TEST_CASE("degenerate triangles after welding are counted and carry no volume") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  p.insert(p.end(), {0, 0, 0});  // a copy of vertex 0
  t.insert(t.end(), {0, 8, 1});
  const Topology topo = build_topology(test::rigid_character(p, t));
  CHECK(topo.degenerate_triangles == 1);
  REQUIRE(topo.components.size() == 1);
  CHECK(topo.components[0].closed);
  CHECK(topo.components[0].rest_volume == 1.0);
}
