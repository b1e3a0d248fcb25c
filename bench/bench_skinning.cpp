// Per-frame cost of the base skinning methods (LBS, DQS, CoR) and the CoR
// precompute, on a generated ~100k-vertex limb and on CesiumMan and Fox.
// Frames are posed beforehand; only Skinner::skin is timed. The methods are
// interleaved round by round so machine noise hits them alike; min and median
// over the rounds are printed, ratios against LBS measured in the same run.
// Usage: volskin_bench_skinning [RINGS SEGMENTS [ASSETS_DIR]]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "volskin/gltf.h"
#include "rig/skinner.h"

using namespace volskin;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// An open tube along +X (length 3, radius 0.25), rings x segments vertices,
// three joints at x = 0, 1, 2, blended by smoothsteps over [0.8, 1.2] and
// [1.8, 2.2]. `jitter` perturbs every blended vertex's weights so that no two
// vertices share a weight vector (the worst case for the CoR precompute).
Character limb(int rings, int segments, double jitter) {
  Character ch;
  ch.source = jitter > 0 ? "generated limb (jittered weights)" : "generated limb";
  ch.joint_count = 3;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double x = 3.0 * r / (rings - 1), phi = 2 * M_PI * s / segments;
      ch.rest_positions.insert(ch.rest_positions.end(), {x, 0.25 * std::cos(phi), 0.25 * std::sin(phi)});
    }
  auto id = [&](int r, int s) { return uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      ch.triangles.insert(ch.triangles.end(),
                          {id(r, s), id(r, s + 1), id(r + 1, s + 1), id(r, s), id(r + 1, s + 1), id(r + 1, s)});
  const uint32_t n = ch.vertex_count();
  ch.rest_normals.assign(size_t(n) * 3, 0.0);
  ch.influences_per_vertex = 2;
  auto smooth = [](double x, double a, double b) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
  };
  for (uint32_t v = 0; v < n; ++v) {
    const double x = ch.rest_positions[size_t(v) * 3];
    const uint32_t lower = x < 1.5 ? 0 : 1;
    double w = smooth(x, lower + 0.8, lower + 1.2);
    if (w > 0 && w < 1) w = std::clamp(w + jitter * std::sin(12.9898 * v), 1e-3, 1 - 1e-3);
    ch.influence_joints.insert(ch.influence_joints.end(), {lower, lower + 1});
    ch.influence_weights.insert(ch.influence_weights.end(), {1 - w, w});
  }
  Instance inst;
  inst.vertex_count = n;
  inst.triangle_count = ch.triangle_count();
  ch.instances.push_back(inst);
  return ch;
}

// Frames of the limb: joint 1 bends about Z and twists about X at x = 1, joint 2
// bends further and stretches a little along its bone at x = 2.
std::vector<Pose> limb_frames(int count) {
  std::vector<Pose> frames;
  auto about = [](double px, Quat q, Vec3 s) {
    Mat4 back = identity4();
    back[12] = -px;
    return multiply(compose_trs({px, 0, 0}, q, s), back);
  };
  auto quat = [](Vec3 axis, double a) {
    return Quat{axis.x * std::sin(a / 2), axis.y * std::sin(a / 2), axis.z * std::sin(a / 2), std::cos(a / 2)};
  };
  for (int k = 0; k < count; ++k) {
    const double t = count > 1 ? double(k) / (count - 1) : 1;
    const Quat bend1 = quat({0, 0, 1}, 2.0 * t), twist1 = quat({1, 0, 0}, 1.5 * t), bend2 = quat({0, 1, 0}, 1.2 * t);
    const Quat q1{bend1.w * twist1.x + bend1.x * twist1.w + bend1.y * twist1.z - bend1.z * twist1.y,
                  bend1.w * twist1.y - bend1.x * twist1.z + bend1.y * twist1.w + bend1.z * twist1.x,
                  bend1.w * twist1.z + bend1.x * twist1.y - bend1.y * twist1.x + bend1.z * twist1.w,
                  bend1.w * twist1.w - bend1.x * twist1.x - bend1.y * twist1.y - bend1.z * twist1.z};
    const Mat4 m0 = identity4();
    const Mat4 m1 = about(1, q1, {1, 1, 1});
    const Mat4 m2 = multiply(m1, about(2, bend2, {1 + 0.2 * t, 1, 1}));
    Pose pose;
    for (const Mat4* m : {&m0, &m1, &m2})
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) pose.joint_matrices.push_back((*m)[size_t(c * 4 + r)]);
    pose.morph_offset = {0};
    frames.push_back(std::move(pose));
  }
  return frames;
}

// Poses of a loaded character's first clip at 30 fps (at most 60 frames).
std::vector<Pose> clip_frames(const Character& ch) { return bench::clip_poses(ch, 60); }

using bench::median_of;

void measure(const Character& ch, const std::vector<Pose>& frames, int rounds) {
  std::printf("\n%s: %u vertices, %u triangles, %d joints, %d influences per vertex, %zu frames\n",
              ch.source.c_str(), ch.vertex_count(), ch.triangle_count(), ch.joint_count, ch.influences_per_vertex,
              frames.size());
  const SkinningMethod methods[3] = {SkinningMethod::Lbs, SkinningMethod::Dqs, SkinningMethod::Cor};
  const char* names[3] = {"LBS", "DQS", "CoR"};
  std::vector<Skinner> skinners;
  skinners.reserve(3);
  for (SkinningMethod m : methods) {
    SkinningOptions o;
    o.method = m;
    skinners.emplace_back(ch, o);
  }
  const Skinner& cor = skinners[2];
  std::printf("  CoR precompute (%u threads): %.3f s, %zu weight groups, %zu pair entries\n",
              std::max(1u, std::thread::hardware_concurrency()), cor.precompute_seconds(), cor.center_groups(),
              cor.center_entries());
  std::vector<Skinner::Workspace> ws;
  for (const Skinner& s : skinners) ws.push_back(s.make_workspace());
  std::vector<double> out(ch.rest_positions.size());
  // Enough repetitions that one measurement takes about 50 ms.
  const auto probe = Clock::now();
  for (const Pose& p : frames) skinners[0].skin(p, ws[0], out.data());
  const double lbs_guess = std::max(1e-7, seconds_since(probe));
  const int reps = std::max(1, int(0.05 / lbs_guess));
  std::vector<double> per_frame[3];
  for (int round = 0; round < rounds; ++round)
    for (int m = 0; m < 3; ++m) {
      const auto start = Clock::now();
      for (int r = 0; r < reps; ++r)
        for (const Pose& p : frames) skinners[size_t(m)].skin(p, ws[size_t(m)], out.data());
      per_frame[m].push_back(seconds_since(start) / double(reps * frames.size()));
    }
  const double lbs_min = *std::min_element(per_frame[0].begin(), per_frame[0].end()), lbs_med = median_of(per_frame[0]);
  std::printf("  per frame (%d rounds x %d reps):   min ms   median ms   min/LBS  median/LBS\n", rounds, reps);
  for (int m = 0; m < 3; ++m) {
    const double mn = *std::min_element(per_frame[m].begin(), per_frame[m].end()), md = median_of(per_frame[m]);
    std::printf("    %s                       %9.4f  %9.4f   %7.2f  %7.2f\n", names[m], 1e3 * mn, 1e3 * md,
                mn / lbs_min, md / lbs_med);
  }
}

void precompute_only(const Character& ch) {
  for (unsigned threads : {1u, 0u}) {
    SkinningOptions o;
    o.method = SkinningMethod::Cor;
    o.threads = threads;
    const Skinner s(ch, o);
    std::printf("  CoR precompute, %s, threads %s: %.3f s, %zu weight groups, %zu pair entries\n",
                ch.source.c_str(), threads ? "1" : "0 (hardware)", s.precompute_seconds(), s.center_groups(),
                s.center_entries());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int rings = argc > 2 ? std::atoi(argv[1]) : 500, segments = argc > 2 ? std::atoi(argv[2]) : 200;
  const std::string assets = argc > 3 ? argv[3] : "../shared/assets";
  std::printf("hardware threads: %u\n", std::thread::hardware_concurrency());
  const Character generated = limb(rings, segments, 0);
  measure(generated, limb_frames(30), 15);
  std::printf("\nCoR precompute alone:\n");
  precompute_only(generated);
  precompute_only(limb(rings, segments, 0.01));
  for (const char* name : {"CesiumMan", "Fox"}) {
    const std::string path = assets + "/" + name + "/glTF-Binary/" + name + ".glb";
    if (!std::filesystem::exists(path)) {
      std::printf("\n%s: skipped (%s is absent)\n", name, path.c_str());
      continue;
    }
    const Character ch = load_character(path);
    measure(ch, clip_frames(ch), 15);
  }
  return 0;
}
