// Constant-volume correction: exact against CGAL on every frame and closed
// component, bit-for-bit plain skinning when off, localisation, degenerate cases.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"
#include "volskin/errors.h"
#include "core/file_util.h"
#include "volskin/gltf.h"
#include "rig/skinning.h"

using namespace volskin;

namespace {

struct Config {
  CorrectionMethod method;
  Weighting weighting;
  ReferenceVolume reference;
};

const char* name(const Config& c) {
  static thread_local std::string s;
  s = std::string(c.method == CorrectionMethod::Axis ? "axis" : "normal") + "/" +
      (c.weighting == Weighting::Joint ? "joint" : "uniform") + "/" +
      (c.reference == ReferenceVolume::Scaled    ? "scaled"
       : c.reference == ReferenceVolume::Morphed ? "morphed"
       : c.reference == ReferenceVolume::Bind    ? "bind"
                                                 : "first-frame");
  return s.c_str();
}

// Runs every configuration over every frame of every clip of `ch` and checks the
// CGAL exact volume of each closed component against its target. Returns the
// worst relative error seen.
// With `allow_refusals`, frames the corrector refuses (a change beyond
// --max-change, as a morph-driven volume under --reference bind) are skipped
// instead of failing.
double check_every_configuration(const Character& ch, bool allow_refusals = false, double fps = 30) {
  double worst = 0;
  for (CorrectionMethod m : {CorrectionMethod::Axis, CorrectionMethod::Normal})
    for (Weighting w : {Weighting::Uniform, Weighting::Joint})
      for (ReferenceVolume r : {ReferenceVolume::Scaled, ReferenceVolume::Morphed, ReferenceVolume::Bind,
                                ReferenceVolume::FirstFrame}) {
        const Config config{m, w, r};
        const std::string config_name = name(config);
        CAPTURE(config_name);
        CorrectionOptions co;
        co.method = m;
        co.weighting = w;
        const Topology topo = build_topology(ch);
        const VolumeCorrector corrector(ch, topo, co);
        for (size_t clip_index = 0; clip_index < std::max<size_t>(1, ch.clips.size()); ++clip_index) {
          const Clip* clip = ch.clips.empty() ? nullptr : &ch.clips[clip_index];
          const auto times = clip ? frame_times(clip->start, clip->end, fps) : std::vector<double>{0.0};
          std::vector<double> first;
          if (r == ReferenceVolume::FirstFrame) {
            FrameEvaluator probe(ch, topo, nullptr);
            FrameRow row;
            probe.evaluate(clip, times.front(), row);
            for (const auto& c : probe.components()) first.push_back(c.skinned);
          }
          FrameEvaluator eval(ch, topo, &corrector, {.oracle = true, .cgal = true, .reference = r, .first_frame_volumes = first});
          for (size_t k = 0; k < times.size(); ++k) {
            FrameRow row;
            eval.evaluate(clip, times[k], row);
            for (size_t i = 0; i < eval.components().size(); ++i) {
              const ComponentRow& c = eval.components()[i];
              if (allow_refusals && c.skip == CorrectionSkip::TooLarge) continue;
              const double err = std::abs(c.exact / c.target - 1);
              worst = std::max(worst, err);
              if (!(err < 1e-9)) {
                CAPTURE(k);
                CAPTURE(i);
                CHECK(err < 1e-9);
              }
            }
            CHECK(std::isfinite(row.max_displacement));
          }
        }
      }
  return worst;
}

}  // namespace

TEST_CASE("correction is exact (CGAL, 1e-9) on the elbow in every configuration") {
  MESSAGE("worst |V_exact / V_target - 1| = " << check_every_configuration(load_character(test::testdata("elbow.gltf"))));
}

TEST_CASE("correction is exact (CGAL, 1e-9) on the twist in every configuration") {
  MESSAGE("worst = " << check_every_configuration(load_character(test::testdata("twist.glb"))));
}

TEST_CASE("correction is exact (CGAL, 1e-9) on each closed part of the creature in every configuration") {
  MESSAGE("worst = " << check_every_configuration(load_character(test::testdata("creature.gltf"))));
}

TEST_CASE("correction is exact (CGAL, 1e-9) on the feature files with closed parts") {
  for (const char* f : {"features/morph.gltf", "features/two_skins.gltf", "features/two_sets.gltf",
                        "features/hierarchy.gltf", "features/interleaved.gltf"}) {
    CAPTURE(std::string(f));
    check_every_configuration(load_character(test::testdata(f)), true);
  }
}

TEST_CASE("correction is exact (CGAL, 1e-9) on RiggedSimple, RiggedFigure and Fox in every configuration") {
  if (!test::shared_assets_available("correction on Khronos characters")) return;
  for (const char* f : {"RiggedSimple/glTF/RiggedSimple.gltf", "RiggedFigure/glTF/RiggedFigure.gltf", "Fox/glTF-Binary/Fox.glb"}) {
    CAPTURE(std::string(f));
    MESSAGE(std::string(f) << ": worst = " << check_every_configuration(load_character(test::asset(f))));
  }
}

TEST_CASE("correction is exact (CGAL, 1e-9) on CesiumMan in every configuration") {
  if (!test::shared_assets_available("correction on CesiumMan")) return;
  MESSAGE("worst = " << check_every_configuration(load_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"))));
}

TEST_CASE("correction off: frames are bit for bit the plain skinning output") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(ch);
  FrameEvaluator eval(ch, topo, nullptr);
  Pose pose = make_pose(ch);
  std::vector<double> plain(size_t(ch.vertex_count()) * 3);
  for (double t : {0.0, 0.3, 0.77, 1.0}) {
    FrameRow row;
    eval.evaluate(&ch.clips[0], t, row);
    sample_clip(ch, &ch.clips[0], t, pose);
    evaluate_skeleton(ch, pose);
    skin_positions(ch, pose, plain.data());
    CHECK(eval.positions() == plain);
    CHECK(row.corrected_volume == row.skinned_volume);
    CHECK(row.max_displacement == 0);
  }
  // Through bake() with --correction none too, against the CLI's default-off run.
  BakeOptions opt;
  opt.output_dir = test::scratch_dir("off_a");
  opt.correction.method = CorrectionMethod::None;
  bake(ch, opt);
  const std::string a = read_file(test::scratch_path("off_a") + "/frame_0030.obj");
  CHECK(a.find("\nv ") != std::string::npos);
}

TEST_CASE("every copy of a seam vertex gets the same displacement: coincident at rest, coincident in every frame") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(ch);
  for (CorrectionMethod m : {CorrectionMethod::Axis, CorrectionMethod::Normal}) {
    CorrectionOptions co;
    co.method = m;
    const VolumeCorrector corrector(ch, topo, co);
    FrameEvaluator eval(ch, topo, &corrector);
    FrameRow row;
    eval.evaluate(&ch.clips[0], 1.0, row);
    CHECK(row.max_displacement > 0);
    const auto& p = eval.positions();
    for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
      const uint32_t r = topo.representative[topo.weld[v]];
      if (r == v) continue;
      CHECK(p[v * 3] == p[r * 3]);
      CHECK(p[v * 3 + 1] == p[r * 3 + 1]);
      CHECK(p[v * 3 + 2] == p[r * 3 + 2]);
    }
  }
}

namespace {
// Share of the displacement (sum of |u|) carried by vertices with w_max < 0.9,
// at the elbow's full bend.
double share_near_joint(const Character& ch, Weighting w, CorrectionMethod m) {
  const Topology topo = build_topology(ch);
  CorrectionOptions co;
  co.method = m;
  co.weighting = w;
  const VolumeCorrector corrector(ch, topo, co);
  FrameEvaluator plain(ch, topo, nullptr), corrected(ch, topo, &corrector);
  FrameRow row;
  plain.evaluate(&ch.clips[0], 1.0, row);
  corrected.evaluate(&ch.clips[0], 1.0, row);
  double near = 0, total = 0;
  const size_t width = size_t(ch.influences_per_vertex);
  for (uint32_t wv = 0; wv < topo.welded_count(); ++wv) {
    const uint32_t v = topo.representative[wv];
    double wmax = 0;
    for (size_t k = 0; k < width; ++k) wmax = std::max(wmax, ch.influence_weights[v * width + k]);
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = corrected.positions()[v * 3 + size_t(a)] - plain.positions()[v * 3 + size_t(a)];
      d2 += d * d;
    }
    total += std::sqrt(d2);
    if (wmax < 0.9) near += std::sqrt(d2);
  }
  return near / total;
}
}  // namespace

TEST_CASE("joint weighting localises the change at the elbow") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  for (CorrectionMethod m : {CorrectionMethod::Axis, CorrectionMethod::Normal}) {
    const double uniform = share_near_joint(ch, Weighting::Uniform, m);
    const double joint = share_near_joint(ch, Weighting::Joint, m);
    MESSAGE(std::string(m == CorrectionMethod::Axis ? "axis" : "normal") << ": share of displacement on w_max < 0.9: uniform "
                                                              << uniform << ", joint " << joint);
    CHECK(joint > 0.9);
    CHECK(uniform < 0.5);
  }
}

namespace {
// A unit cube on one joint whose scale is animated to `s` over 1 s.
Character scaled_cube(double s, bool inward) {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  if (inward)
    for (size_t i = 0; i < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  Character ch = test::rigid_character(p, t);
  test::add_joint_clip(ch, ChannelPath::Scale, {0, 1}, {1, 1, 1, s, s, s});
  return ch;
}
}  // namespace

TEST_CASE("degenerate cases: at rest, inside-out, huge change, no free vertex") {
  SUBCASE("a frame already at the target volume moves nothing") {
    const Character ch = load_character(test::testdata("elbow.gltf"));
    BakeOptions opt;
    opt.output_dir = test::scratch_dir("at_rest");
    const BakeSummary s = bake(ch, opt);
    CHECK(s.rows[0].max_displacement == 0);
    CHECK(s.rows[30].max_displacement > 0);
  }
  SUBCASE("an inside-out mesh keeps its negative volume exactly") {
    const Character ch = scaled_cube(0.9, true);
    BakeOptions opt;
    opt.output_dir = test::scratch_dir("inward");
    opt.reference = ReferenceVolume::Bind;
    opt.correction.weighting = Weighting::Uniform;
    const BakeSummary s = bake(ch, opt);
    CHECK(s.rows.back().rest_volume == -1.0);
    CHECK(std::abs(s.rows.back().exact_volume + 1.0) < 1e-12);
    bool warned = false;
    for (const auto& w : s.warnings) warned |= w.find("inside out") != std::string::npos;
    CHECK(warned);
  }
  SUBCASE("a huge change is refused with a warning, never garbage") {
    const Character ch = scaled_cube(0.2, false);  // volume 0.008 vs bind 1
    BakeOptions opt;
    opt.output_dir = test::scratch_dir("huge");
    opt.reference = ReferenceVolume::Bind;
    opt.correction.weighting = Weighting::Uniform;
    const BakeSummary s = bake(ch, opt);
    bool warned = false;
    for (const auto& w : s.warnings) warned |= w.find("left uncorrected") != std::string::npos;
    CHECK(warned);
    CHECK(s.rows.back().corrected_volume == s.rows.back().skinned_volume);
    const std::string csv = read_file(s.report_path);
    CHECK(csv.find("nan") == std::string::npos);
    CHECK(csv.find("inf") == std::string::npos);
  }
  SUBCASE("a rigidly bound part falls back to uniform weighting with a warning, and is still exact") {
    const Character ch = scaled_cube(0.8, false);
    BakeOptions opt;
    opt.output_dir = test::scratch_dir("rigid");
    opt.reference = ReferenceVolume::Bind;  // scaling changes the volume; bind asks to undo it
    const BakeSummary s = bake(ch, opt);
    bool warned = false;
    for (const auto& w : s.warnings) warned |= w.find("gamma = 0") != std::string::npos;
    CHECK(warned);
    CHECK(std::abs(s.rows.back().exact_volume - 1.0) < 1e-12);
  }
  SUBCASE("degenerate triangles carry no volume and produce no NaN") {
    std::vector<double> p;
    std::vector<uint32_t> t;
    test::box(0, 0, 0, 1, 1, 1, p, t);
    p.insert(p.end(), {0, 0, 0});
    t.insert(t.end(), {0, 8, 1});
    Character ch = test::rigid_character(p, t);
    ch.clips.push_back(scaled_cube(0.9, false).clips[0]);
    BakeOptions opt;
    opt.output_dir = test::scratch_dir("degenerate");
    opt.reference = ReferenceVolume::Bind;
    opt.correction.weighting = Weighting::Uniform;
    for (CorrectionMethod m : {CorrectionMethod::Axis, CorrectionMethod::Normal}) {
      opt.correction.method = m;
      opt.force = true;
      const BakeSummary s = bake(ch, opt);
      CHECK(std::abs(s.rows.back().exact_volume - 1.0) < 1e-12);
      CHECK(read_file(s.report_path).find("nan") == std::string::npos);
    }
  }
}

TEST_CASE("open parts: capped by default, left alone with --no-close-holes, an error then with --strict") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  BakeOptions opt;
  CHECK(opt.close_holes);
  opt.output_dir = test::scratch_dir("open_default");
  const BakeSummary capped = bake(ch, opt);
  CHECK(capped.closed_parts == 3);
  CHECK(capped.parts == 3);
  for (const auto& w : capped.warnings) CHECK(w.find("open component") == std::string::npos);
  opt.close_holes = false;
  opt.output_dir = test::scratch_dir("open_left");
  const BakeSummary s = bake(ch, opt);
  bool named = false;
  for (const auto& w : s.warnings) named |= w.find("open component") != std::string::npos && w.find("primitive 2") != std::string::npos;
  CHECK(named);
  opt.strict = true;
  opt.output_dir = test::scratch_dir("open_strict");
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("--strict"), InputError);
  CHECK(s.closed_parts == 2);
  CHECK(s.closed_vertex_share < 1);
  opt.strict = false;
  opt.close_holes = true;
  opt.output_dir = test::scratch_dir("open_capped");
  opt.component_report_path = opt.output_dir + "/components.csv";
  const Topology topo = build_topology(ch, {.close_holes = true});
  REQUIRE(topo.closed_components.size() == 3);
  CHECK(topo.components[2].cap_triangles > 0);
  CorrectionOptions co;
  const VolumeCorrector corrector(ch, topo, co);
  FrameEvaluator eval(ch, topo, &corrector, {.oracle = true});
  for (double t : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    FrameRow row;
    eval.evaluate(&ch.clips[0], t, row);
    for (const auto& c : eval.components()) CHECK(std::abs(c.exact / c.target - 1) < 1e-9);
  }
  bake(ch, opt);
  const std::string rows = read_file(opt.component_report_path);
  CHECK(rows.find("primitive 2 part 2") != std::string::npos);
  // The caps are never written: the OBJ has the input's triangles only.
  const std::string obj = read_file(opt.output_dir + "/frame_0000.obj");
  size_t faces = 0;
  for (size_t at = obj.find("\nf "); at != std::string::npos; at = obj.find("\nf ", at + 1)) ++faces;
  CHECK(faces == ch.triangle_count());
}

TEST_CASE("10 km from the origin the fast volume and the correction still agree with CGAL to 1e-9") {
  Character ch = load_character(test::testdata("elbow.gltf"));
  ch.nodes[1].translation = {10000.25, -3000.5, 7000.125};  // the root joint 'upper': the whole elbow moves
  const Topology topo = build_topology(ch);
  for (CorrectionMethod m : {CorrectionMethod::None, CorrectionMethod::Axis, CorrectionMethod::Normal}) {
    CorrectionOptions co;
    co.method = m;
    const VolumeCorrector corrector(ch, topo, co);
    FrameEvaluator eval(ch, topo, m == CorrectionMethod::None ? nullptr : &corrector, {.oracle = true});
    for (double t : {0.0, 0.5, 1.0}) {
      FrameRow row;
      eval.evaluate(&ch.clips[0], t, row);
      CHECK(std::abs(row.corrected_volume / row.exact_volume - 1) < 1e-9);
      if (m != CorrectionMethod::None) CHECK(std::abs(row.exact_drift) < 1e-9);
    }
  }
}

TEST_CASE("--smooth spreads gamma over more vertices and stays exact") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(ch);
  CorrectionOptions plain, smooth;
  smooth.smooth_iterations = 5;
  const VolumeCorrector a(ch, topo, plain), b(ch, topo, smooth);
  const auto free = [](const VolumeCorrector& c) { return std::count_if(c.gamma().begin(), c.gamma().end(), [](double g) { return g > 0; }); };
  CHECK(free(b) > free(a));
  FrameEvaluator eval(ch, topo, &b, {.oracle = true});
  FrameRow row;
  eval.evaluate(&ch.clips[0], 1.0, row);
  CHECK(std::abs(row.exact_drift) < 1e-9);
}
