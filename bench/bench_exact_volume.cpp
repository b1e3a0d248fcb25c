// Cost of one volume evaluation, three ways, on the same closed mesh:
//   float   volume6_about (volume.h): the plain double sum the corrector uses;
//   exact   FastExactVolume (mesh/fast_exact_volume.h), every kernel this CPU has;
//   CGAL    ExactVolume (exact_volume.h): Epeck, PMP::volume, the oracle.
// The mesh is a generated UV sphere (default 316 x 318: ~100k vertices, ~200k
// triangles) off the origin, radii perturbed so coordinates are generic
// doubles; it is measured as generated (float and exact only) and welded by
// build_topology (all three); optional glTF characters are measured per
// closed component as the bake does. Variants run round-robin so machine noise hits them alike; times
// are per call, min and median over the repetitions, wall clock and thread CPU.
// Usage: volskin_bench_exact_volume [SEGMENTS STACKS [CHARACTER.gltf ...]]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"
#include "mesh/exact_volume.h"
#include "volskin/gltf.h"
#include "mesh/fast_exact_volume.h"
#include "volskin/topology.h"
#include "mesh/volume.h"

using namespace volskin;

namespace {

using bench::thread_cpu_seconds;

struct Timing {
  std::vector<double> wall, cpu;
  double min_wall() const { return *std::min_element(wall.begin(), wall.end()); }
  double median_wall() const {
    std::vector<double> w = wall;
    std::sort(w.begin(), w.end());
    return w[w.size() / 2];
  }
  double min_cpu() const { return *std::min_element(cpu.begin(), cpu.end()); }
};

struct Variant {
  Variant(std::string n, std::function<double()> f, int e = 1) : name(std::move(n)), run(std::move(f)), every(e) {}
  std::string name;
  std::function<double()> run;
  int every;  // runs on every `every`-th round (CGAL is slow)
  Timing t;
  double value = 0;
};

void measure(std::vector<Variant>& vs, int rounds) {
  for (int r = 0; r < rounds; ++r)
    for (Variant& v : vs) {
      if (r % v.every) continue;
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_seconds();
      v.value = v.run();
      v.t.cpu.push_back(thread_cpu_seconds() - c0);
      v.t.wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
}

void report(const std::vector<Variant>& vs) {
  for (const Variant& v : vs)
    std::printf("  %-16s min %9.3f ms  median %9.3f ms  (cpu min %9.3f ms, %zu runs)  value %.17g\n", v.name.c_str(),
                v.t.min_wall() * 1e3, v.t.median_wall() * 1e3, v.t.min_cpu() * 1e3, v.t.wall.size(), v.value);
  const Variant& fl = vs[0];
  const Variant& cgal = vs.back();
  for (size_t i = 1; i + 1 < vs.size(); ++i) {
    const Variant& ex = vs[i];
    std::printf("  %-16s exact/float %.2f (median %.2f, cpu %.2f)   CGAL/exact %.0f (median %.0f, cpu %.0f)\n",
                ex.name.c_str(), ex.t.min_wall() / fl.t.min_wall(), ex.t.median_wall() / fl.t.median_wall(),
                ex.t.min_cpu() / fl.t.min_cpu(), cgal.t.min_wall() / ex.t.min_wall(),
                cgal.t.median_wall() / ex.t.median_wall(), cgal.t.min_cpu() / ex.t.min_cpu());
  }
}

const char* isa_name(VolumeIsa isa) {
  return isa == VolumeIsa::Avx512 ? "avx512" : isa == VolumeIsa::Avx2 ? "avx2" : "scalar";
}

// The kernels this CPU runs, widest first, each once.
std::vector<VolumeIsa> kernels() {
  std::vector<VolumeIsa> out;
  for (VolumeIsa want : {VolumeIsa::Avx512, VolumeIsa::Avx2, VolumeIsa::Scalar}) {
    const VolumeIsa got = FastExactVolume(Rounding::NearestEven, want).isa();
    if (std::find(out.begin(), out.end(), got) == out.end()) out.push_back(got);
  }
  return out;
}

// A one-joint character holding the mesh, so that build_topology gives the
// oracle its components.
Character rigid(const std::vector<double>& p, const std::vector<uint32_t>& t) {
  Character ch;
  ch.source = "generated";
  ch.nodes.resize(2);
  ch.nodes[0].name = "joint";
  ch.nodes[1].name = "mesh";
  ch.nodes[1].mesh = 0;
  ch.nodes[1].skin = 0;
  ch.node_order = {0, 1};
  Skin skin;
  skin.joints = {0};
  skin.inverse_bind = {identity4()};
  ch.skins.push_back(skin);
  ch.joint_count = 1;
  ch.mesh_names = {"sphere"};
  ch.rest_positions = p;
  ch.triangles = t;
  const uint32_t n = ch.vertex_count();
  ch.rest_normals.assign(size_t(n) * 3, 0.0);
  ch.uvs.assign(size_t(n) * 2, 0.0f);
  ch.has_uv.assign(n, 0);
  ch.has_normal.assign(n, 0);
  ch.influences_per_vertex = 1;
  ch.influence_joints.assign(n, 0);
  ch.influence_weights.assign(n, 1.0);
  Instance inst;
  inst.node = 1, inst.mesh = 0, inst.skin = 0;
  inst.vertex_count = n;
  inst.triangle_count = ch.triangle_count();
  ch.instances.push_back(inst);
  PrimitiveRange prim;
  prim.instance = 0, prim.mesh = 0, prim.primitive = 0;
  prim.vertex_count = n;
  prim.triangle_count = inst.triangle_count;
  ch.primitives.push_back(prim);
  return ch;
}

void bench_topology(const char* label, const Topology& topo, int rounds, int cgal_every) {
  std::vector<TriangleRange> ranges;
  for (uint32_t ci : topo.closed_components)
    ranges.push_back({topo.components[ci].first_triangle, topo.components[ci].triangle_count});
  size_t tris = 0;
  for (const TriangleRange& r : ranges) tris += r.count;
  std::printf("%s: %u welded vertices, %zu closed components, %zu triangles\n", label, topo.welded_count(),
              ranges.size(), tris);
  const double* welded = topo.welded_rest.data();
  std::vector<double> per(ranges.size());
  std::vector<Variant> vs;
  vs.emplace_back("float", [&] {
                  double total = 0;
                  for (uint32_t ci : topo.closed_components) total += component_volume(topo, topo.components[ci], welded);
                  return total;
                });
  std::vector<FastExactVolume> engines;
  for (VolumeIsa isa : kernels()) engines.emplace_back(Rounding::NearestEven, isa);
  for (FastExactVolume& e : engines)
    vs.emplace_back(std::string("exact ") + isa_name(e.isa()), [&] {
      return e.compute(topo.component_triangles.data(), ranges.data(), ranges.size(), welded, topo.welded_count(),
                       per.data());
    });
  ExactVolume oracle(topo);
  vs.emplace_back("CGAL", [&] { return oracle.compute(welded, per.data()); }, cgal_every);
  measure(vs, rounds);
  report(vs);
  const FastExactVolume::Stats& st = engines[0].stats();
  std::printf("  blocks (%s): %zu binned, %zu redone with the spill, %zu integer\n", isa_name(engines[0].isa()),
              st.fast_blocks, st.careful_blocks, st.integer_blocks);
}

// The plain arrays as generated (rings in order: better locality than the
// welded layout build_topology makes), float against the exact kernels only.
void bench_arrays(const std::vector<double>& p, const std::vector<uint32_t>& t, int rounds) {
  const size_t nt = t.size() / 3, nv = p.size() / 3;
  std::printf("generated sphere, arrays in generation order: %zu vertices, %zu triangles\n", nv, nt);
  std::vector<Variant> vs;
  vs.emplace_back("float", [&] { return signed_volume(t.data(), nt, p.data()); });
  std::vector<FastExactVolume> engines;
  for (VolumeIsa isa : kernels()) engines.emplace_back(Rounding::NearestEven, isa);
  const TriangleRange all{0, nt};
  for (FastExactVolume& e : engines)
    vs.emplace_back(std::string("exact ") + isa_name(e.isa()),
                    [&] { return e.compute(t.data(), &all, 1, p.data(), nv, nullptr); });
  measure(vs, rounds);
  for (const Variant& v : vs)
    std::printf("  %-16s min %9.3f ms  median %9.3f ms  (cpu min %9.3f ms, %zu runs)  value %.17g\n", v.name.c_str(),
                v.t.min_wall() * 1e3, v.t.median_wall() * 1e3, v.t.min_cpu() * 1e3, v.t.wall.size(), v.value);
  for (size_t i = 1; i < vs.size(); ++i)
    std::printf("  %-16s exact/float %.2f (median %.2f, cpu %.2f)\n", vs[i].name.c_str(),
                vs[i].t.min_wall() / vs[0].t.min_wall(), vs[i].t.median_wall() / vs[0].t.median_wall(),
                vs[i].t.min_cpu() / vs[0].t.min_cpu());
}

}  // namespace

int main(int argc, char** argv) {
  const int seg = argc > 2 ? std::atoi(argv[1]) : 316, stacks = argc > 2 ? std::atoi(argv[2]) : 318;
  // A sphere of radius 0.5 about (0.1, 0.9, 0.05), radii perturbed by 1 %:
  // it straddles the x = 0 and z = 0 planes like a character's limb would.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  const double c[3] = {0.1, 0.9, 0.05}, r = 0.5;
  std::vector<double> p = {c[0], c[1] + r, c[2], c[0], c[1] - r, c[2]};
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < seg; ++j) {
      const double th = M_PI * i / stacks, ph = 2 * M_PI * j / seg, rr = r * (1 + 0.01 * u(rng));
      p.insert(p.end(), {c[0] + rr * std::sin(th) * std::cos(ph), c[1] + rr * std::cos(th),
                         c[2] - rr * std::sin(th) * std::sin(ph)});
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
  bench_arrays(p, t, 60);
  const Topology topo = build_topology(rigid(p, t));
  bench_topology("generated sphere, welded (as the bake sees it)", topo, 60, 10);
  for (int i = 3; i < argc; ++i) bench_topology(argv[i], build_topology(load_character(argv[i])), 400, 10);
  return 0;
}
