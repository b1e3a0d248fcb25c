// Skinning with closed-form answers, and bakes of the real characters checked
// against CGAL.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"
#include "core/file_util.h"
#include "correction/target_volume.h"
#include "volskin/gltf.h"
#include "rig/skinning.h"
#include "volskin/topology.h"
#include "mesh/volume.h"

using namespace volskin;

TEST_CASE("one joint rotating about Y moves every vertex by the closed-form rotation") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(1, 0, 0, 2, 1, 1, p, t);
  Character ch = test::rigid_character(p, t);
  // 0 -> 90 deg about Y
  test::add_joint_clip(ch, ChannelPath::Rotation, {0, 1}, {0, 0, 0, 1, 0, std::sin(M_PI / 4), 0, std::cos(M_PI / 4)});

  Pose pose = make_pose(ch);
  std::vector<double> out(p.size());
  for (double time : {0.0, 0.25, 0.5, 1.0}) {
    sample_clip(ch, &ch.clips[0], time, pose);
    evaluate_skeleton(ch, pose);
    skin_positions(ch, pose, out.data());
    const double a = M_PI / 2 * time;  // slerp is uniform in angle
    for (size_t v = 0; v < p.size() / 3; ++v) {
      const double x = p[v * 3], y = p[v * 3 + 1], z = p[v * 3 + 2];
      CHECK(out[v * 3] == doctest::Approx(std::cos(a) * x + std::sin(a) * z).epsilon(1e-14));
      CHECK(out[v * 3 + 1] == doctest::Approx(y).epsilon(1e-14));
      CHECK(out[v * 3 + 2] == doctest::Approx(-std::sin(a) * x + std::cos(a) * z).epsilon(1e-14));
    }
  }
}

TEST_CASE("joint scale keys scale the target volume by det(A)") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  Character ch = test::rigid_character(p, t);
  test::add_joint_clip(ch, ChannelPath::Scale, {0, 1}, {1, 1, 1, 2, 1, 1.5});
  const Topology topo = build_topology(ch);
  FrameEvaluator eval(ch, topo, nullptr, {.oracle = true});
  FrameRow row;
  eval.evaluate(&ch.clips[0], 1.0, row);
  CHECK(row.rest_volume == 1.0);
  CHECK(row.target_volume == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(row.skinned_volume == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(row.exact_volume == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(std::abs(row.skinned_drift) < 1e-15);
}

namespace {
// The target volume computed the long way, vertex by vertex: the reference
// the precomputed joint shares are checked against.
double per_vertex_target(const Character& ch, const Topology& topo, size_t ci, const double* dets) {
  const Component& c = topo.components[ci];
  const size_t width = size_t(ch.influences_per_vertex);
  double weighted = 0, area = 0;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo.component_vertices[c.first_vertex + k];
    const uint32_t v = topo.representative[w];
    double d = 0;
    for (size_t i = 0; i < width; ++i)
      d += ch.influence_weights[v * width + i] * dets[ch.influence_joints[v * width + i]];
    weighted += topo.vertex_area[w] * d;
    area += topo.vertex_area[w];
  }
  return area > 0 ? c.rest_volume * (weighted / area) : c.rest_volume;
}
}  // namespace

TEST_CASE("the precomputed joint shares give the same target volume as the per-vertex mean") {
  if (!test::shared_assets_available("target volume shares on CesiumMan")) return;
  const Character ch = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  const Topology topo = build_topology(ch);
  Pose pose = make_pose(ch);
  std::vector<double> dets(size_t(ch.joint_count));
  for (double t : {0.1, 0.9, 1.7}) {
    sample_clip(ch, &ch.clips[0], t, pose);
    evaluate_skeleton(ch, pose);
    joint_determinants(ch, pose, dets.data());
    double mean = 0;
    for (const auto& [j, share] : joint_area_shares(ch, topo, 0)) mean += share * dets[j];
    CHECK(topo.components[0].rest_volume * mean == doctest::Approx(per_vertex_target(ch, topo, 0, dets.data())).epsilon(1e-14));
    CHECK(mean != 1.0);  // CesiumMan's clip has scale keys
  }
}

namespace {
struct Asset {
  const char* path;
  uint32_t vertices, triangles;
  int joints, animations;
  bool closed;
};
const Asset kAssets[] = {
    {"RiggedSimple/glTF/RiggedSimple.gltf", 160, 188, 2, 1, true},
    {"RiggedFigure/glTF/RiggedFigure.gltf", 370, 256, 19, 1, true},
    {"CesiumMan/glTF/CesiumMan.gltf", 3273, 4672, 19, 1, true},
    {"CesiumMan/glTF-Binary/CesiumMan.glb", 3273, 4672, 19, 1, true},
    {"Fox/glTF/Fox.gltf", 1728, 576, 24, 3, true},
    {"Fox/glTF-Binary/Fox.glb", 1728, 576, 24, 3, true},
    {"SimpleSkin/glTF/SimpleSkin.gltf", 10, 8, 2, 1, false},
};
}  // namespace

TEST_CASE("the Khronos characters load with the published counts and close after welding") {
  if (!test::shared_assets_available("Khronos characters")) return;
  for (const Asset& a : kAssets) {
    CAPTURE(a.path);
    const Character ch = load_character(test::asset(a.path));
    CHECK(ch.vertex_count() == a.vertices);
    CHECK(ch.triangle_count() == a.triangles);
    CHECK(ch.joint_count == a.joints);
    CHECK(int(ch.clips.size()) == a.animations);
    const Topology topo = build_topology(ch);
    CHECK(topo.components.size() == 1);
    CHECK(topo.closed_components.size() == (a.closed ? 1u : 0u));
  }
}

TEST_CASE("every Khronos clip bakes, the fast volume agrees with CGAL to 1e-9 on every frame") {
  if (!test::shared_assets_available("Khronos bakes")) return;
  for (const Asset& a : kAssets) {
    const Character ch = load_character(test::asset(a.path));
    for (size_t clip = 0; clip < ch.clips.size(); ++clip) {
      CAPTURE(a.path);
      CAPTURE(clip);
      BakeOptions opt;
      opt.output_dir = test::scratch_dir("khronos_bake");
      opt.animation = std::to_string(clip);
      opt.format = OutputFormat::None;
      opt.correction.method = CorrectionMethod::None;
      const BakeSummary s = bake(ch, opt);
      const Clip& c = ch.clips[clip];
      CHECK(s.frames == size_t(std::lround((c.end - c.start) * 30)) + 1);
      CHECK(s.rows.front().time == c.start);
      // t_K = min(t0 + K / F, t1): the clip end itself only when K / F reaches it.
      CHECK(s.rows.back().time == std::min(c.start + double(s.frames - 1) / 30, c.end));
      for (const FrameRow& r : s.rows) {
        if (!a.closed) {
          CHECK(std::isnan(r.skinned_drift));
          continue;
        }
        CHECK(std::abs(r.skinned_volume / r.exact_volume - 1) < 1e-9);
        CHECK(r.corrected_volume == r.skinned_volume);
        CHECK(r.max_displacement == 0);
      }
    }
  }
}

TEST_CASE("plain LBS loses volume on the Khronos characters as their README says") {
  if (!test::shared_assets_available("Khronos volume loss")) return;
  BakeOptions opt;
  opt.output_dir = test::scratch_dir("khronos_loss");
  opt.format = OutputFormat::None;
  opt.animation = "Run";
  opt.correction.method = CorrectionMethod::None;
  const BakeSummary fox = bake(load_character(test::asset("Fox/glTF-Binary/Fox.glb")), opt);
  double lo = 1, hi = -1;
  for (const FrameRow& r : fox.rows) lo = std::min(lo, r.exact_drift), hi = std::max(hi, r.exact_drift);
  MESSAGE("Fox Run exact drift from " << lo << " to " << hi);
  CHECK(lo < -0.08);
  CHECK(hi > 0.02);
}

TEST_CASE("thread count does not change a single bit of the output") {
  if (!test::shared_assets_available("thread determinism on CesiumMan")) return;
  const Character ch = load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  BakeOptions opt;
  opt.fps = 10;
  opt.output_dir = test::scratch_dir("threads1");
  opt.threads = 1;
  const BakeSummary one = bake(ch, opt);
  opt.output_dir = test::scratch_dir("threads2");
  opt.threads = 2;
  const BakeSummary two = bake(ch, opt);
  opt.output_dir = test::scratch_dir("threads3");
  opt.threads = 3;
  const BakeSummary three = bake(ch, opt);
  CHECK(format_report(one.rows) == format_report(two.rows));
  CHECK(format_report(one.rows) == format_report(three.rows));
  CHECK(one.cgal_checked_frames == three.cgal_checked_frames);
  for (size_t k = 0; k < one.frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04zu.obj", k);
    const std::string first = read_file(test::scratch_path("threads1") + name);
    CHECK(first == read_file(test::scratch_path("threads2") + name));
    CHECK(first == read_file(test::scratch_path("threads3") + name));
  }
}
