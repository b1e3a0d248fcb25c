// The exact accumulator and the fast exact volume against CGAL's exact
// arithmetic: the reference is the sum of CGAL::volume(origin, a, b, c) with
// Epeck (exact() as it goes), and every result is checked to be the exact value
// rounded once -- to nearest-even by exact comparison with the rational, and,
// in Rounding::TowardZero, bit-equal to CGAL::to_double of it (GMP's
// mpq_get_d truncates, so CGAL's to_double is faithful, not nearest).
#include <doctest/doctest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "test_support.h"
#include "mesh/exact_volume.h"
#include "volskin/gltf.h"
#include "mesh/exact_sum.h"
#include "mesh/fast_exact_volume.h"
#include "volskin/pose.h"
#include "rig/skinning.h"
#include "volskin/topology.h"

using namespace volskin;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using ET = std::decay_t<decltype(std::declval<FT>().exact())>;

const VolumeIsa kIsas[] = {VolumeIsa::Scalar, VolumeIsa::Avx2, VolumeIsa::Avx512};

const char* isa_name(VolumeIsa isa) {
  switch (isa) {
    case VolumeIsa::Scalar: return "scalar";
    case VolumeIsa::Avx2: return "avx2";
    case VolumeIsa::Avx512: return "avx512";
    default: return "auto";
  }
}

struct Mesh {
  std::vector<double> p;    // 3 per vertex
  std::vector<uint32_t> t;  // index triples
  size_t vertices() const { return p.size() / 3; }
  size_t triangles() const { return t.size() / 3; }
};

// sum of CGAL::volume(origin, a, b, c) over triangles [first, first + count).
ET cgal_volume(const Mesh& m, size_t first, size_t count) {
  const K::Point_3 o(0, 0, 0);
  FT v = 0;
  for (size_t i = first; i < first + count; ++i) {
    const double* a = &m.p[size_t(m.t[3 * i]) * 3];
    const double* b = &m.p[size_t(m.t[3 * i + 1]) * 3];
    const double* c = &m.p[size_t(m.t[3 * i + 2]) * 3];
    v += CGAL::volume(o, K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]), K::Point_3(c[0], c[1], c[2]));
    CGAL::exact(v);
  }
  return v.exact();
}
ET cgal_volume(const Mesh& m) { return cgal_volume(m, 0, m.triangles()); }

uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

ET absd(const ET& x) { return x < 0 ? ET(-x) : x; }

// r is `exact` rounded to nearest, ties to even (+-inf beyond the range).
bool is_nearest(double r, const ET& exact) {
  const ET two1024 = ET(std::ldexp(1.0, 1023)) * 2;  // the neighbour of DBL_MAX without an exponent limit
  const ET limit = two1024 - ET(std::ldexp(1.0, 970));  // the midpoint above DBL_MAX
  if (std::isinf(r)) return r > 0 ? exact >= limit : exact <= -limit;
  if (std::isnan(r)) return false;
  const ET d = absd(exact - ET(r));
  const double up = std::nextafter(r, INFINITY), down = std::nextafter(r, -INFINITY);
  const ET du = std::isinf(up) ? absd(exact - two1024) : absd(exact - ET(up));
  const ET dd = std::isinf(down) ? absd(exact + two1024) : absd(exact - ET(down));
  if (d > du || d > dd) return false;
  if (d == du || d == dd) return (bits(r) & 1) == 0;  // a tie goes to the even neighbour
  return true;
}

// What the oracle reports: CGAL::to_double of the exact value.
double oracle_double(const ET& e) { return CGAL::to_double(e); }

struct Counts {
  int checked = 0, nearest_differs_from_to_double = 0;
};

// Checks every kernel on `m` (one range) in both roundings.
void check_mesh(const Mesh& m, const char* what, Counts* counts = nullptr, FastExactVolume::Stats* stats_out = nullptr) {
  const ET e = cgal_volume(m);  // CGAL::volume is det / 6: e is the volume itself
  const double truncated = oracle_double(e);
  const TriangleRange all{0, m.triangles()};
  for (VolumeIsa isa : kIsas) {
    FastExactVolume rn(Rounding::NearestEven, isa), rz(Rounding::TowardZero, isa);
    const double v = rn.compute(m.t.data(), &all, 1, m.p.data(), m.vertices(), nullptr);
    const double z = rz.compute(m.t.data(), &all, 1, m.p.data(), m.vertices(), nullptr);
    INFO(what << ", kernel " << isa_name(rn.isa()) << ": nearest " << v << ", truncated " << z << ", CGAL to_double "
              << truncated);
    CHECK(is_nearest(v, e));
    CHECK(bits(z) == bits(truncated));
    if (stats_out && isa == VolumeIsa::Scalar) *stats_out = rn.stats();
  }
  CHECK(exact_signed_volume(m.t.data(), m.triangles(), m.p.data()) ==
        FastExactVolume().compute(m.t.data(), &all, 1, m.p.data(), m.vertices(), nullptr));
  if (counts) {
    ++counts->checked;
    FastExactVolume rn;
    if (rn.compute(m.t.data(), &all, 1, m.p.data(), m.vertices(), nullptr) != truncated)
      ++counts->nearest_differs_from_to_double;
  }
}

// A UV sphere (closed, outward) of radius ~r about c, radii perturbed by
// `noise` (relative).
Mesh uv_sphere(int seg, int stacks, double r, const double* c, double noise, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Mesh m;
  m.p = {c[0], c[1] + r, c[2], c[0], c[1] - r, c[2]};
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < seg; ++j) {
      const double th = M_PI * i / stacks, ph = 2 * M_PI * j / seg, rr = r * (1 + noise * u(rng));
      m.p.insert(m.p.end(), {c[0] + rr * std::sin(th) * std::cos(ph), c[1] + rr * std::cos(th),
                             c[2] - rr * std::sin(th) * std::sin(ph)});
    }
  auto ring = [&](int i, int j) { return uint32_t(2 + (i - 1) * seg + (j % seg)); };
  for (int j = 0; j < seg; ++j) {
    m.t.insert(m.t.end(), {0, ring(1, j), ring(1, j + 1)});
    m.t.insert(m.t.end(), {1, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i < stacks - 1; ++i) {
      m.t.insert(m.t.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.t.insert(m.t.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  return m;
}

Mesh box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Mesh m;
  test::box(x0, y0, z0, x1, y1, z1, m.p, m.t);
  return m;
}

void scale_mesh(Mesh& m, double s) {
  for (double& x : m.p) x *= s;
}

}  // namespace

TEST_CASE("ExactSum: sums and triple products of random doubles, rounded once, match CGAL") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    // Exponents from a narrow band up to the whole double range (subnormals,
    // products that overflow or underflow in double).
    const int span = trial < 50 ? 10 : trial < 100 ? 200 : 1100;
    // |u| < 1 and exponents up to 1024: finite; down to -1100: subnormals and zeros.
    auto draw = [&] { return std::ldexp(u(rng), std::min(1024, int(rng() % (2 * span + 1)) - span)); };
    ExactSum s, first_half;
    FT ref = 0;
    const int n = 1 + int(rng() % 40);
    for (int i = 0; i < n; ++i) {
      ExactSum& target = i < n / 2 ? first_half : s;
      if (rng() % 2) {
        const double x = draw();
        target.add(x);
        ref += FT(x);
      } else {
        const double a = draw(), b = draw(), c = draw();
        target.add_product3(a, b, c);
        ref += FT(a) * FT(b) * FT(c);
      }
      CGAL::exact(ref);
    }
    s.merge(first_half);  // per-thread partials
    const ET e = ref.exact();
    INFO("trial " << trial << ": " << s.round_to_double());
    CHECK(is_nearest(s.round_to_double(), e));
    CHECK(bits(s.round_to_double(Rounding::TowardZero)) == bits(CGAL::to_double(e)));
    CHECK(is_nearest(s.round_div6(), ET(e / 6)));
    CHECK(bits(s.round_div6(Rounding::TowardZero)) == bits(CGAL::to_double(ET(e / 6))));
    CHECK(s.sign() == int(CGAL::sign(e)));
  }
}

TEST_CASE("ExactSum: one value, or a few bits, divided by 6") {
  // Values with few significant digits: the division must run on below them.
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    double x;
    switch (i % 4) {
      case 0: x = double(int64_t(rng() % 1000) - 500); break;                      // small integers
      case 1: x = std::ldexp(double(rng() % 64 + 1), int(rng() % 2100) - 1100); break;  // a few bits anywhere
      case 2: x = std::ldexp(u(rng), int(rng() % 2100) - 1074); break;              // any double
      default: x = std::ldexp(1.0, int(rng() % 2098) - 1074) * (rng() % 2 ? 3 : -3); break;  // exact thirds
    }
    if (!std::isfinite(x)) continue;
    ExactSum s;
    s.add(x);
    INFO("x = " << x);
    CHECK(is_nearest(s.round_div6(), ET(ET(x) / 6)));
    CHECK(bits(s.round_div6(Rounding::TowardZero)) == bits(CGAL::to_double(ET(ET(x) / 6))));
    CHECK(s.round_to_double() == x);
  }
}

TEST_CASE("ExactSum: cancellation to zero, ties, subnormal and overflowing results, poisoning") {
  ExactSum s;
  s.add(1e300);
  s.add_product3(1e200, 1e200, 1e-100);
  s.add_product3(-1e200, 1e200, 1e-100);
  s.add(-1e300);
  CHECK(s.sign() == 0);
  CHECK(s.round_to_double() == 0.0);
  // 1 + 2^-53 is a tie between 1 and 1 + 2^-52: even is 1; 1 + 3 * 2^-53 rounds up.
  s.clear();
  s.add(1.0);
  s.add(std::ldexp(1.0, -53));
  CHECK(s.round_to_double() == 1.0);
  s.add(std::ldexp(1.0, -52));
  CHECK(s.round_to_double() == 1.0 + std::ldexp(1.0, -51));
  // A tie broken by a far-away sticky bit.
  s.clear();
  s.add(1.0);
  s.add(std::ldexp(1.0, -53));
  s.add_product3(std::ldexp(1.0, -1000), std::ldexp(1.0, -1000), std::ldexp(1.0, -1000));
  CHECK(s.round_to_double() == 1.0 + std::ldexp(1.0, -52));
  CHECK(s.round_to_double(Rounding::TowardZero) == 1.0);
  // 6 * (1 + 2^-53) / 6: division by 6 of an exact value is exact here.
  s.clear();
  s.add(6.0);
  s.add(6 * std::ldexp(1.0, -53));
  CHECK(s.round_div6() == 1.0);
  // Products far below the smallest subnormal and far above the largest double.
  s.clear();
  s.add_product3(std::ldexp(1.0, -1074), std::ldexp(1.0, -1074), 3.0);
  CHECK(s.sign() == 1);
  CHECK(s.round_to_double() == 0.0);
  s.clear();
  s.add_product3(std::ldexp(1.0, -537), std::ldexp(1.0, -537), 1.5);  // 1.5 * 2^-1074: rounds to even 2^-1073
  CHECK(s.round_to_double() == std::ldexp(1.0, -1073));
  s.clear();
  s.add_product3(1e300, 1e300, -1e300);
  CHECK(s.round_to_double() == -std::numeric_limits<double>::infinity());
  s.add_product3(1e300, 1e300, 1e300);
  s.add_product3(1e300, 1e300, 1e-300);
  CHECK(is_nearest(s.round_to_double(), ET(1e300) * ET(1e300) * ET(1e-300)));
  // Non-finite input poisons.
  s.add(std::numeric_limits<double>::infinity());
  CHECK(s.poisoned());
  CHECK(std::isnan(s.round_to_double()));
  CHECK(std::isnan(s.round_div6()));
  s.clear();
  CHECK_FALSE(s.poisoned());
  s.add_product3(1.0, std::numeric_limits<double>::quiet_NaN(), 2.0);
  CHECK(std::isnan(s.round_to_double()));
}

TEST_CASE("fast exact volume: perturbed spheres and boxes match CGAL in every kernel") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Counts counts;
  for (int trial = 0; trial < 24; ++trial) {
    const double c[3] = {u(rng), u(rng), u(rng)};
    const Mesh m = uv_sphere(8 + trial % 17, 5 + trial % 9, 0.2 + std::abs(u(rng)), c, 0.05, rng);
    check_mesh(m, "sphere", &counts);
  }
  // A sphere big enough for several blocks and a tail in every kernel.
  const double c[3] = {0.1, 0.9, 0.05};
  check_mesh(uv_sphere(61, 43, 0.5, c, 0.01, rng), "big sphere", &counts);
  check_mesh(box(0, 0, 0, 2, 3, 4), "box", &counts);
  check_mesh(box(-0.1, 0.3, -7, 0.7, 0.30000000000000004, 1e-3), "thin box", &counts);
  // An empty mesh and a mesh of zeros.
  Mesh empty;
  CHECK(exact_signed_volume(empty.t.data(), 0, empty.p.data()) == 0.0);
  Mesh zeros = box(0, 0, 0, 1, 1, 1);
  for (double& x : zeros.p) x = 0;
  check_mesh(zeros, "all zeros");
  MESSAGE(counts.checked << " meshes: the nearest double differs from CGAL's to_double (truncation) in "
                         << counts.nearest_differs_from_to_double);
}

TEST_CASE("fast exact volume: huge, tiny and subnormal-producing coordinates") {
  std::mt19937_64 rng(12);
  const double c[3] = {0.3, -0.2, 0.1};
  for (double s : {1e100, 1e150, 1e200, 1e300, 1e-100, 1e-105, 1e-150, 1e-200, 1e-300, 4e-320}) {
    Mesh m = uv_sphere(9, 6, 1.0, c, 0.1, rng);
    scale_mesh(m, s);
    INFO("scale " << s);
    FastExactVolume::Stats st;
    check_mesh(m, "scaled sphere", nullptr, &st);
    if (s == 4e-320) CHECK(st.integer_blocks > 0);  // subnormal coordinates: the integer path
  }
  // The same shape at 1e150 overflows, at 1e-150 underflows, consistently.
  Mesh big = uv_sphere(9, 6, 1.0, c, 0.1, rng), tiny = big;
  scale_mesh(big, 1e150);
  scale_mesh(tiny, 1e-150);
  CHECK(exact_signed_volume(big.t.data(), big.triangles(), big.p.data()) == INFINITY);
  CHECK(exact_signed_volume(tiny.t.data(), tiny.triangles(), tiny.p.data()) == 0.0);
  // Coordinates 1e200 and 1e-200 in one mesh: no single scale fits.
  Mesh mixed = uv_sphere(9, 6, 1.0, c, 0.1, rng);
  for (size_t i = 0; i < mixed.p.size(); i += 7) mixed.p[i] *= 1e200;
  for (size_t i = 3; i < mixed.p.size(); i += 11) mixed.p[i] *= 1e-200;
  check_mesh(mixed, "1e200 and 1e-200 mixed");
}

TEST_CASE("fast exact volume: far from the origin, and massive cancellation") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  // 1e7 offset, 1e-3 detail.
  const double c[3] = {1e7, -2e7, 3e7};
  check_mesh(uv_sphere(23, 11, 1e-3, c, 0.2, rng), "1e7 offset");
  // A box at 1e6 a few ulps wide (ulp(1e6) = 2^-33): its volume is ~1e-30 while
  // the coordinate products are ~1e18, so the sum cancels to one part in 1e48.
  const double o = 1e6, ulp = std::ldexp(1.0, -33);
  for (int trial = 0; trial < 6; ++trial) {
    Mesh m = box(o, o, o, o + 3 * ulp, o + 2 * ulp, o + 5 * ulp);
    for (double& x : m.p) x += ulp * double(int(rng() % 3) - 1);  // corners moved by whole ulps
    const ET e = cgal_volume(m);
    CHECK(CGAL::abs(e) < ET(1e-27));
    FastExactVolume::Stats st;
    check_mesh(m, "ulp box at 1e6", nullptr, &st);
  }
  // A sphere 1e-20 across at 1e5: products of nearly equal coordinates.
  const double far[3] = {1e5, 1e5, -1e5};
  check_mesh(uv_sphere(12, 7, 1e-9, far, 0.3, rng), "tiny sphere far away");
}

TEST_CASE("fast exact volume: adversarial triangle soups with random signs and exponents") {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  size_t careful = 0, integer = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int span = trial < 10 ? 4 : trial < 20 ? 60 : trial < 30 ? 300 : 1000;
    Mesh m;
    const size_t nv = 3 + rng() % 200, nt = 1 + rng() % 400;
    for (size_t i = 0; i < 3 * nv; ++i) {
      const uint64_t kind = rng() % 16;
      m.p.push_back(kind == 0 ? 0.0 : std::ldexp(u(rng), std::min(1024, int(rng() % (2 * span + 1)) - span)));
    }
    for (size_t i = 0; i < 3 * nt; ++i) m.t.push_back(uint32_t(rng() % nv));
    FastExactVolume::Stats st;
    check_mesh(m, "soup", nullptr, &st);
    careful += st.careful_blocks;
    integer += st.integer_blocks;
  }
  // The spill and the integer path both ran (and the checks above held).
  CHECK(careful > 0);
  CHECK(integer > 0);
}

TEST_CASE("fast exact volume: several ranges, non-finite coordinates") {
  std::mt19937_64 rng(15);
  const double c1[3] = {0, 0, 0}, c2[3] = {3, 1, -2};
  Mesh a = uv_sphere(20, 9, 1.0, c1, 0.05, rng), b = uv_sphere(7, 5, 0.5, c2, 0.05, rng);
  Mesh m = a;
  const uint32_t off = uint32_t(m.vertices());
  m.p.insert(m.p.end(), b.p.begin(), b.p.end());
  for (uint32_t i : b.t) m.t.push_back(i + off);
  const TriangleRange ranges[3] = {{0, a.triangles()}, {a.triangles(), b.triangles()}, {0, m.triangles()}};
  const ET ea = cgal_volume(m, 0, a.triangles()), eb = cgal_volume(m, a.triangles(), b.triangles());
  for (VolumeIsa isa : kIsas) {
    FastExactVolume f(Rounding::NearestEven, isa);
    double per[3];
    const double total = f.compute(m.t.data(), ranges, 3, m.p.data(), m.vertices(), per);
    CHECK(is_nearest(per[0], ea));
    CHECK(is_nearest(per[1], eb));
    CHECK(is_nearest(per[2], ET(ea + eb)));
    CHECK(is_nearest(total, ET(2 * (ea + eb))));  // the exact sum of the exact range volumes
    CHECK(is_nearest(f.last_total6().round_div6(), ET(2 * (ea + eb))));
  }
  // A small part near the origin beside a big one: its products fall below
  // the bins at the array's scale, and its blocks are redone at their own.
  {
    const double c0[3] = {1e-4, -2e-4, 1e-4}, c3[3] = {50, 60, -70};
    Mesh small = uv_sphere(40, 20, 1e-3, c0, 0.05, rng), large = uv_sphere(10, 6, 20, c3, 0.05, rng);
    Mesh both = small;
    const uint32_t o2 = uint32_t(both.vertices());
    both.p.insert(both.p.end(), large.p.begin(), large.p.end());
    for (uint32_t i : large.t) both.t.push_back(i + o2);
    const TriangleRange r2[2] = {{0, small.triangles()}, {small.triangles(), large.triangles()}};
    const ET es = cgal_volume(both, 0, small.triangles()), el = cgal_volume(both, small.triangles(), large.triangles());
    for (VolumeIsa isa : kIsas) {
      FastExactVolume f(Rounding::NearestEven, isa);
      double per2[2];
      CHECK(is_nearest(f.compute(both.t.data(), r2, 2, both.p.data(), both.vertices(), per2), ET(es + el)));
      CHECK(is_nearest(per2[0], es));
      CHECK(is_nearest(per2[1], el));
      CHECK(f.stats().rescaled_blocks > 0);
    }
  }
  // A NaN in range 1 makes range 1 and the total NaN; range 0 is unaffected.
  Mesh bad = m;
  bad.p[size_t(off) * 3 + 1] = std::numeric_limits<double>::quiet_NaN();
  double per[2];
  FastExactVolume f;
  const double total = f.compute(bad.t.data(), ranges, 2, bad.p.data(), bad.vertices(), per);
  CHECK(is_nearest(per[0], ea));
  CHECK(std::isnan(per[1]));
  CHECK(std::isnan(total));
  bad.p[size_t(off) * 3 + 1] = -std::numeric_limits<double>::infinity();
  CHECK(std::isnan(exact_signed_volume(bad.t.data(), bad.triangles(), bad.p.data())));
  // A NaN in a vertex no triangle uses changes nothing.
  Mesh unused = a;
  unused.p.insert(unused.p.end(), {std::nan(""), 1.0, 2.0});
  CHECK(is_nearest(exact_signed_volume(unused.t.data(), unused.triangles(), unused.p.data()), cgal_volume(a)));
}

TEST_CASE("fast exact volume: the bundled characters, per closed component, equal the CGAL oracle") {
  for (const char* name : {"elbow.gltf", "twist.glb", "creature.gltf"}) {
    const std::string path = test::testdata(name);
    if (!std::filesystem::exists(path)) {
      MESSAGE("SKIPPED: " << path << " is absent");
      continue;
    }
    const Character ch = load_character(path);
    const Topology topo = build_topology(ch);
    REQUIRE(!topo.closed_components.empty());
    std::vector<TriangleRange> ranges;
    for (uint32_t ci : topo.closed_components)
      ranges.push_back({topo.components[ci].first_triangle, topo.components[ci].triangle_count});
    ExactVolume oracle(topo);
    Pose pose = make_pose(ch);
    std::vector<double> pos(size_t(ch.vertex_count()) * 3), welded(size_t(topo.welded_count()) * 3);
    std::vector<double> want(ranges.size()), got(ranges.size()), nearest(ranges.size());
    // The rest pose and a few skinned frames (generic doubles, rotation noise).
    const Clip* clip = ch.clips.empty() ? nullptr : &ch.clips[0];
    std::vector<double> times = {0};
    if (clip) times = frame_times(clip->start, clip->end, 7);
    size_t careful = 0;
    for (double t : times) {
      sample_clip(ch, clip, t, pose);
      evaluate_skeleton(ch, pose);
      skin_positions(ch, pose, pos.data());
      gather_welded(topo, pos.data(), welded.data());
      const double want_total = oracle.compute(welded.data(), want.data());
      for (VolumeIsa isa : kIsas) {
        FastExactVolume rz(Rounding::TowardZero, isa), rn(Rounding::NearestEven, isa);
        const double total = rz.compute(topo.component_triangles.data(), ranges.data(), ranges.size(), welded.data(),
                                        topo.welded_count(), got.data());
        rn.compute(topo.component_triangles.data(), ranges.data(), ranges.size(), welded.data(), topo.welded_count(),
                   nearest.data());
        careful += rz.stats().careful_blocks;
        INFO(name << " at t = " << t << ", kernel " << isa_name(rz.isa()));
        CHECK(bits(total) == bits(want_total));
        for (size_t i = 0; i < ranges.size(); ++i) {
          CHECK(bits(got[i]) == bits(want[i]));
          // The nearest double is the truncated one or its neighbour away from zero.
          CHECK((nearest[i] == got[i] || nearest[i] == std::nextafter(got[i], got[i] < 0 ? -INFINITY : INFINITY)));
        }
      }
    }
    // One frame's components checked to nearest against the rationals.
    Mesh m;
    m.p = welded;
    m.t = topo.component_triangles;
    for (size_t i = 0; i < ranges.size(); ++i) CHECK(is_nearest(nearest[i], cgal_volume(m, ranges[i].first, ranges[i].count)));
    MESSAGE(std::string(name) << ": " << ranges.size() << " closed components x " << times.size() << " frames bit-equal to "
                 << "ExactVolume (TowardZero); blocks redone with the spill: " << careful);
  }
}
