// Volumes of analytic solids, against the closed form and CGAL's exact value.
#include <doctest/doctest.h>

#include <cmath>

#include "test_support.h"
#include "mesh/exact_volume.h"
#include "volskin/topology.h"
#include "mesh/volume.h"

using namespace volskin;

TEST_CASE("box volume is exact") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 2, 3, 4, p, t);
  CHECK(signed_volume(t.data(), t.size() / 3, p.data()) == 24.0);
  // Reversed faces give the negative volume.
  for (size_t i = 0; i < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  CHECK(signed_volume(t.data(), t.size() / 3, p.data()) == -24.0);
}

TEST_CASE("regular tetrahedron and octahedron against closed forms") {
  // Tetrahedron with vertices at alternate cube corners: V = a^3 / 3 for cube edge a.
  const std::vector<double> tet = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
  const std::vector<uint32_t> tt = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
  CHECK(signed_volume(tt.data(), 4, tet.data()) == doctest::Approx(8.0 / 3).epsilon(1e-15));
  // Octahedron |x|+|y|+|z| <= r: V = 4 r^3 / 3.
  const double r = 1.5;
  const std::vector<double> oct = {r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r};
  const std::vector<uint32_t> ot = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  CHECK(signed_volume(ot.data(), 8, oct.data()) == doctest::Approx(4 * r * r * r / 3).epsilon(1e-15));
}

TEST_CASE("a UV sphere's volume converges to 4/3 pi r^3, and matches CGAL exactly") {
  const int seg = 64, stacks = 32;
  const double r = 0.7;
  std::vector<double> p = {0, r, 0, 0, -r, 0};
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < seg; ++j) {
      const double th = M_PI * i / stacks, ph = 2 * M_PI * j / seg;
      p.insert(p.end(), {r * std::sin(th) * std::cos(ph), r * std::cos(th), -r * std::sin(th) * std::sin(ph)});
    }
  auto ring = [&](int i, int j) { return uint32_t(2 + (i - 1) * seg + (j % seg)); };
  std::vector<uint32_t> t;
  for (int j = 0; j < seg; ++j) {
    t.insert(t.end(), {0, ring(1, j), ring(1, j + 1)});
    t.insert(t.end(), {1, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i < stacks - 1; ++i) {
      t.insert(t.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      t.insert(t.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  const double v = signed_volume(t.data(), t.size() / 3, p.data());
  CHECK(v > 0);
  CHECK(std::abs(v / (4.0 / 3 * M_PI * r * r * r) - 1) < 5e-3);

  const Character ch = test::rigid_character(p, t);
  const Topology topo = build_topology(ch);
  REQUIRE(topo.closed_components.size() == 1);
  ExactVolume oracle(topo);
  double per[1];
  const double exact = oracle.compute(topo.welded_rest.data(), per);
  CHECK(std::abs(v / exact - 1) < 1e-12);
}

TEST_CASE("far from the origin the fast volume still agrees with CGAL to 1e-9") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  // A 1 m box 10 km away, with awkward (non-representable) coordinates.
  test::box(10000.1, -9999.3, 10000.7, 10001.1 + 1e-7, -9998.3, 10001.9, p, t);
  const Character ch = test::rigid_character(p, t);
  const Topology topo = build_topology(ch);
  ExactVolume oracle(topo);
  double per[1];
  const double exact = oracle.compute(topo.welded_rest.data(), per);
  const double fast = signed_volume(topo.component_triangles.data(), 12, topo.welded_rest.data());
  CHECK(std::abs(fast / exact - 1) < 1e-9);
  // The naive sum about the world origin loses most digits at that distance.
  double naive = 0;
  for (size_t i = 0; i < t.size(); i += 3) {
    const double* a = &p[t[i] * 3];
    const double* b = &p[t[i + 1] * 3];
    const double* c = &p[t[i + 2] * 3];
    naive += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  MESSAGE("naive relative error at 10 km: " << std::abs(naive / 6 / exact - 1) << ", centred: " << std::abs(fast / exact - 1));
}
