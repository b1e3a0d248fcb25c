// Loader features against the documented answers in testdata/README.md.
#include <doctest/doctest.h>

#include <cmath>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "rig/skinning.h"
#include "volskin/topology.h"

using namespace volskin;

namespace {

// Skinned positions of `path` at `time` in clip `clip` ("" = first; "-" = none).
std::vector<double> skinned(const Character& ch, const std::string& clip, double time) {
  const Clip* c = clip == "-" ? nullptr : find_clip(ch, clip);
  Pose pose = make_pose(ch);
  sample_clip(ch, c, time, pose);
  evaluate_skeleton(ch, pose);
  std::vector<double> out(size_t(ch.vertex_count()) * 3);
  skin_positions(ch, pose, out.data());
  return out;
}

void check_vertex(const std::vector<double>& p, uint32_t v, double x, double y, double z, double eps = 1e-6) {
  CAPTURE(v);
  if (eps == 0) {
    CHECK(p[v * 3] == x);
    CHECK(p[v * 3 + 1] == y);
    CHECK(p[v * 3 + 2] == z);
    return;
  }
  CHECK(p[v * 3] == doctest::Approx(x).epsilon(eps).scale(1));
  CHECK(p[v * 3 + 1] == doctest::Approx(y).epsilon(eps).scale(1));
  CHECK(p[v * 3 + 2] == doctest::Approx(z).epsilon(eps).scale(1));
}

Character feature(const std::string& name) { return load_character(test::testdata("features/" + name)); }

}  // namespace

TEST_CASE("STEP, LINEAR and CUBICSPLINE channels of a clip that starts at t = 1") {
  struct Row { double t, x, y, z; };
  const Row step[] = {{0.5, 0, 0, 0}, {1.5, 0, 0, 0}, {2, 1, 0, 0}, {3, 1, 0, 0}, {4, 1, 2, 0}, {5, 1, 2, 0}};
  const Row linear[] = {{0.5, 0, 0, 0}, {1.5, 0.5, 0, 0}, {2, 1, 0, 0}, {3, 1, 1, 0}, {4, 1, 2, 0}, {5, 1, 2, 0}};
  const Row cubic[] = {{0.5, 0, 0, 0}, {1.5, 0.75, -0.125, 0}, {2, 1, 0, 0}, {2.5, 1, 0.3125, 0}, {3, 1, 1, -0.5}, {5, 1, 2, 0}};
  const std::pair<const char*, const Row*> files[] = {
      {"interp_step.gltf", step}, {"interp_linear.gltf", linear}, {"interp_cubic.gltf", cubic}};
  for (const auto& [file, rows] : files) {
    CAPTURE(file);
    const Character ch = feature(file);
    REQUIRE(ch.clips.size() == 1);
    CHECK(ch.clips[0].start == 1.0);
    CHECK(ch.clips[0].end == 4.0);
    for (int i = 0; i < 6; ++i) {
      CAPTURE(rows[i].t);
      const auto p = skinned(ch, "", rows[i].t);
      check_vertex(p, 0, rows[i].x, rows[i].y, rows[i].z, 1e-12);
      check_vertex(p, 7, rows[i].x + 1, rows[i].y + 1, rows[i].z + 1, 1e-12);
    }
  }
}

TEST_CASE("rotation keys slerp along the shortest path") {
  const Character ch = feature("interp_slerp.gltf");
  check_vertex(skinned(ch, "", 0.5), 1, 0.707107, 0, -0.707107);
  check_vertex(skinned(ch, "", 1.5), 1, 0.965926, 0, -0.258819);  // +15 deg, not 195
  check_vertex(skinned(ch, "", 1.5), 7, 1.224745, 1, 0.707107);
  check_vertex(skinned(ch, "", 2.0), 7, -0.366025, 1, 1.366025);
}

TEST_CASE("node hierarchy: non-joint animated root, a matrix joint, TRS joints, the skinned node's transform is ignored") {
  const Character ch = feature("hierarchy.gltf");
  CHECK(ch.nodes[1].has_matrix);
  const auto bind = skinned(ch, "", 0.0);
  check_vertex(bind, 0, 0, 0, 0);
  check_vertex(bind, 1, 1, 0, 0);
  check_vertex(bind, 2, 0, 1, 0);
  check_vertex(bind, 3, 0, 0, 1);
  const auto half = skinned(ch, "", 0.5);
  check_vertex(half, 2, 1.121320, 2.292893, 1);
  check_vertex(half, 3, 1.828427, 1.585786, 2);
  const auto end = skinned(ch, "", 1.0);
  check_vertex(end, 0, 0, 0, 2);
  check_vertex(end, 1, 1, 0, 2);
  check_vertex(end, 2, 1, 4, 2);
  check_vertex(end, 3, 2, 4, 3);
  // The global matrix of joint b at t = 1 (row-major in the README).
  Pose pose = make_pose(ch);
  sample_clip(ch, &ch.clips[0], 1.0, pose);
  evaluate_skeleton(ch, pose);
  const Mat4& gb = pose.global[2];
  const double expected[16] = {-2, 0, 0, 0, 0, 0, 4, 0, 0, 2, 0, 0, -1, 3, 5, 1};  // column-major
  for (int i = 0; i < 16; ++i) CHECK(gb[size_t(i)] == doctest::Approx(expected[i]).epsilon(1e-6).scale(1));
}

TEST_CASE("sparse accessors, with and without a base buffer view") {
  const Character ch = feature("sparse.gltf");
  check_vertex(ch.rest_positions, 2, 0, 1, 0, 0);
  check_vertex(ch.rest_positions, 7, 1, 1, 1, 0);
  check_vertex(ch.rest_positions, 3, 0.5, 0.5, 0, 0);
  const auto bind = skinned(ch, "-", 0.0);  // default morph weight 0.5 on the sparse target
  check_vertex(bind, 5, 0.5, 0.25, 0.5, 0);
  const auto end = skinned(ch, "", 1.0);
  check_vertex(end, 5, 0.5, 0.25, 1.5, 1e-12);
  check_vertex(end, 7, 1, 1, 2, 1e-12);
}

TEST_CASE("interleaved buffer views with byte strides and normalized unsigned short weights") {
  const Character ch = feature("interleaved.gltf");
  CHECK(ch.has_uv[0] == 1);
  CHECK(ch.uvs[5 * 2] == 1.0f);   // TEXCOORD_0 = (x, z) of the position
  CHECK(ch.uvs[5 * 2 + 1] == 1.0f);
  const auto p = skinned(ch, "", 1.0);
  check_vertex(p, 1, 1, 0.142855, 0);
  check_vertex(p, 4, 0, 0.571435, 1);
  check_vertex(p, 7, 1, 2, 1);
}

TEST_CASE("non-indexed primitive welds to a closed cube") {
  const Character ch = feature("nonindexed.gltf");
  CHECK(ch.vertex_count() == 36);
  CHECK(ch.triangle_count() == 12);
  const Topology topo = build_topology(ch);
  CHECK(topo.welded_count() == 8);
  REQUIRE(topo.closed_components.size() == 1);
  CHECK(topo.components[0].rest_volume == 1.0);
  const auto p = skinned(ch, "", 0.5);
  for (uint32_t v = 0; v < 36; ++v) CHECK(p[v * 3] == ch.rest_positions[v * 3] + 1);
}

TEST_CASE("morph targets with default and animated weights: morph first, then skin") {
  const Character ch = feature("morph.gltf");
  REQUIRE(ch.instances[0].morph_target_count == 2);
  const auto bind = skinned(ch, "-", 0.0);
  check_vertex(bind, 7, 1, 1.5, 1, 0);
  const auto p = skinned(ch, "", 0.5);
  check_vertex(p, 7, 1, 1.5, -1.25);
  check_vertex(p, 1, 0, 0, -1.25);
  check_vertex(p, 6, 1, 1.5, 0);
}

TEST_CASE("two skins, three skinned nodes, one mesh instanced twice") {
  const Character ch = feature("two_skins.gltf");
  REQUIRE(ch.instances.size() == 3);
  CHECK(ch.instances[0].vertex_count == 8);
  CHECK(ch.instances[1].vertex_count == 4);
  CHECK(ch.instances[2].vertex_count == 8);
  CHECK(ch.instances[2].first_vertex == 12);
  const Topology topo = build_topology(ch);
  CHECK(topo.closed_components.size() == 3);  // the two cube instances are separate parts
  const auto p = skinned(ch, "", 1.0);
  check_vertex(p, 7, 2, 1, 1);          // cube_A vertex 7 + (1,0,0)
  check_vertex(p, 12 + 7, 1, 2, 1);     // cube_B vertex 7 + (0,1,0)
  check_vertex(p, 8 + 2, 0, 2, 1);      // tetra_B v2
  check_vertex(p, 8 + 3, 0, 1, 2);      // tetra_B v3
}

TEST_CASE("two JOINTS/WEIGHTS sets give five influences") {
  const Character ch = feature("two_sets.gltf");
  CHECK(ch.influences_per_vertex == 5);
  check_vertex(skinned(ch, "", 1.0), 7, 2.5, 1.5, 1.5, 1e-12);
}

TEST_CASE("weights that do not sum to 1 are normalized, with a warning that counts them") {
  const Character ch = feature("unnormalized.gltf");
  bool warned = false;
  for (const auto& w : ch.warnings) warned |= w.find("3 vertices") != std::string::npos;
  CHECK(warned);
  const auto p = skinned(ch, "", 1.0);
  check_vertex(p, 1, 2, 0, 0);
  check_vertex(p, 6, 1, 1, 1);
}

TEST_CASE("several animations, chosen by name or index") {
  const Character ch = feature("multi_anim.gltf");
  REQUIRE(ch.clips.size() == 2);
  CHECK(find_clip(ch, "jump") == &ch.clips[1]);
  CHECK(find_clip(ch, "1") == &ch.clips[1]);
  CHECK(find_clip(ch, "idle") == &ch.clips[0]);
  CHECK(find_clip(ch, "") == &ch.clips[0]);
  CHECK(ch.clips[1].start == 0.5);
  CHECK(ch.clips[1].end == 2.5);
  CHECK_THROWS_AS(find_clip(ch, "2"), InputError);
  CHECK_THROWS_WITH(find_clip(ch, "walk"), doctest::Contains("'jump'"));
}

TEST_CASE("a skin without animation bakes its bind pose as one frame") {
  const Character ch = feature("bind_only.gltf");
  CHECK(ch.clips.empty());
  BakeOptions opt;
  opt.output_dir = test::scratch_dir("bind_only");
  const BakeSummary s = bake(ch, opt);
  CHECK(s.frames == 1);
  CHECK(s.rows[0].time == 0);
  CHECK(std::abs(s.rows[0].exact_drift) < 1e-15);
}

TEST_CASE("creature: two closed parts and an open one, UV seams, normalized byte weights, byte indices") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  CHECK(ch.primitives.size() == 3);
  const Topology topo = build_topology(ch);
  REQUIRE(topo.components.size() == 3);
  CHECK(topo.components[0].closed);
  CHECK(topo.components[1].closed);
  CHECK_FALSE(topo.components[2].closed);
  CHECK(topo.components[2].boundary_edges > 0);
  // Each vertex's weights sum to 1 after decoding 8-bit normalized values.
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    double sum = 0;
    for (int k = 0; k < ch.influences_per_vertex; ++k) sum += ch.influence_weights[v * size_t(ch.influences_per_vertex) + size_t(k)];
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-15));
  }
}

TEST_CASE("elbow: welded closed cylinder with the documented LBS positions") {
  for (const char* file : {"elbow.gltf", "twist.glb"}) {
    CAPTURE(file);
    const Character ch = load_character(test::testdata(file));
    CHECK(ch.vertex_count() == 1075);
    CHECK(ch.triangle_count() == 1968);
    const Topology topo = build_topology(ch);
    CHECK(topo.welded_count() == 986);
    REQUIRE(topo.closed_components.size() == 1);
    // Regular 24-gon prism, closed form 0.388228568 (float32 vertices: ~1e-8 off).
    CHECK(topo.components[0].rest_volume == doctest::Approx(0.388228568).epsilon(1e-7));
  }
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const auto p = skinned(ch, "bend", 0.75);  // 90 deg
  check_vertex(p, 1000, 0.75, 1, 0);
  check_vertex(p, 1074, 1, 1, 0);
  check_vertex(p, 500, 0.875, 0.125, 0);
  check_vertex(p, 450, 0.876562, 0.195312, 0);
}

TEST_CASE("KHR_mesh_quantization is supported (integer attributes decode per the spec)") {
  const Character ch = load_character(test::testdata("bad/quantized.gltf"));
  CHECK(ch.vertex_count() == 8);
}
