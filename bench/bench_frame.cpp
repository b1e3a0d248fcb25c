// The per-frame kernels of a bake, each on its own, on real or generated
// characters: base skinnings (LBS as the bake runs it, and the Skinner's LBS,
// DQS, CoR), the float volume of the closed components, the fast exact volume,
// CGAL's, and the vertex normals. Poses are sampled beforehand (up to 30 frames
// of the first clip); the kernels are interleaved round by round so machine
// noise hits them alike; per frame: min and median thread CPU time, and min wall.
// Prints one line per character and kernel, "bench_frame NAME KERNEL cpu_min_ms
// cpu_median_ms wall_min_ms", for scripts/tools/bench_table.py.
// Usage: volskin_bench_frame [--rounds N] CHARACTER...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bench_util.h"
#include "mesh/exact_volume.h"
#include "mesh/fast_exact_volume.h"
#include "mesh/normals.h"
#include "rig/skinner.h"
#include "rig/skinning.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

using namespace volskin;

namespace {

struct Kernel {
  std::string name;
  std::function<void(const Pose&)> run;  // one frame
  int every = 1;                         // > 1: slow (CGAL), run on two rounds only
  std::vector<double> cpu, wall;         // per frame
};

void bench_character(const std::string& path, int rounds) {
  const Character ch = load_character(path);
  const Topology topo = build_topology(ch);
  const std::vector<Pose> frames = bench::clip_poses(ch, 30);
  const std::string name = std::filesystem::path(path).stem().string();
  std::vector<double> pos(ch.rest_positions.size()), welded(size_t(topo.welded_count()) * 3), normals(pos.size());
  std::vector<double> per(topo.closed_components.size()), scratch;
  std::vector<TriangleRange> ranges;
  for (uint32_t ci : topo.closed_components)
    ranges.push_back({topo.components[ci].first_triangle, topo.components[ci].triangle_count});
  skin_positions(ch, frames.back(), pos.data());
  gather_welded(topo, pos.data(), welded.data());
  std::vector<Skinner> skinners;
  skinners.reserve(3);
  for (SkinningMethod m : {SkinningMethod::Lbs, SkinningMethod::Dqs, SkinningMethod::Cor})
    skinners.emplace_back(ch, SkinningOptions{.method = m});
  std::vector<Skinner::Workspace> ws;
  for (const Skinner& s : skinners) ws.push_back(s.make_workspace());
  FastExactVolume fast(Rounding::TowardZero);
  ExactVolume cgal(topo);
  double sink = 0;
  std::vector<Kernel> ks;
  ks.push_back({"lbs", [&](const Pose& p) { skin_positions(ch, p, pos.data()); }});
  const char* skin_names[3] = {"skinner_lbs", "skinner_dqs", "skinner_cor"};
  for (size_t i = 0; i < 3; ++i)
    ks.push_back({skin_names[i], [&, i](const Pose& p) { skinners[i].skin(p, ws[i], pos.data()); }});
  ks.push_back({"float_volume", [&](const Pose&) {
                  for (uint32_t ci : topo.closed_components) sink += component_volume(topo, topo.components[ci], welded.data());
                }});
  ks.push_back({"fast_exact_volume", [&](const Pose&) {
                  sink += fast.compute(topo.component_triangles.data(), ranges.data(), ranges.size(), welded.data(),
                                       topo.welded_count(), per.data());
                }});
  ks.push_back({"cgal_volume", [&](const Pose&) { sink += cgal.compute(welded.data(), per.data()); }, 1000});
  ks.push_back({"normals", [&](const Pose&) {
                  compute_vertex_normals(topo, ch.triangles.data(), ch.triangle_count(), pos.data(), scratch,
                                         normals.data());
                }});
  for (int r = 0; r < rounds; ++r)
    for (Kernel& k : ks) {
      // CGAL (about 1,000 times the others): one frame, on the first and the middle round.
      const bool one = k.every > 1;
      if (one && r != 0 && r != rounds / 2) continue;
      const size_t n = one ? 1 : frames.size();
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = bench::thread_cpu_seconds();
      for (size_t f = 0; f < n; ++f) k.run(frames[f]);
      k.cpu.push_back((bench::thread_cpu_seconds() - c0) / double(n));
      k.wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() / double(n));
    }
  std::printf("bench_frame %s vertices %u triangles %u closed %zu frames %zu (%g)\n", name.c_str(), ch.vertex_count(),
              ch.triangle_count(), topo.closed_components.size(), frames.size(), sink);
  const FastExactVolume::Stats& st = fast.stats();
  std::printf("bench_frame %s fast_exact_blocks binned %zu rescaled %zu careful %zu integer %zu\n", name.c_str(),
              st.fast_blocks, st.rescaled_blocks, st.careful_blocks, st.integer_blocks);
  for (const Kernel& k : ks)
    std::printf("bench_frame %s %s %.6f %.6f %.6f\n", name.c_str(), k.name.c_str(), 1e3 * bench::min_of(k.cpu),
                1e3 * bench::median_of(k.cpu), 1e3 * bench::min_of(k.wall));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 9, first = 1;
  if (argc > 2 && std::strcmp(argv[1], "--rounds") == 0) rounds = std::atoi(argv[2]), first = 3;
  if (first >= argc || rounds < 1) {
    std::fprintf(stderr, "usage: %s [--rounds N] CHARACTER...\n", argv[0]);
    return 2;
  }
  for (int i = first; i < argc; ++i) bench_character(argv[i], rounds);
  return 0;
}
