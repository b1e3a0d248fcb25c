// The smooth correction, joint regions, painted weights and base skinnings
// under the correction: exact against CGAL, and where they move the surface.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.h"
#include "core/file_util.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"
#include "rig/skinner.h"

using namespace volskin;
using json = nlohmann::json;

namespace {

struct SmoothConfig {
  const char* name;
  SkinningMethod base;
  VolumeConstraint constraint;
  Weighting weighting;
  bool bend = false;
};

const SmoothConfig kConfigs[] = {
    {"lbs/part/joint", SkinningMethod::Lbs, VolumeConstraint::Part, Weighting::Joint},
    {"lbs/region/joint", SkinningMethod::Lbs, VolumeConstraint::Region, Weighting::Joint},
    {"lbs/part/uniform", SkinningMethod::Lbs, VolumeConstraint::Part, Weighting::Uniform},
    {"dqs/region/joint", SkinningMethod::Dqs, VolumeConstraint::Region, Weighting::Joint},
    {"cor/region/joint", SkinningMethod::Cor, VolumeConstraint::Region, Weighting::Joint},
    {"lbs/region/joint/bend", SkinningMethod::Lbs, VolumeConstraint::Region, Weighting::Joint, true},
    {"lbs/part/joint/bend", SkinningMethod::Lbs, VolumeConstraint::Part, Weighting::Joint, true},
};

// Every frame of every clip, every closed component: CGAL's exact volume of the
// corrected positions against the target. Returns the worst relative error.
double check_smooth_exact(const Character& ch, double mu) {
  double worst = 0;
  const Topology topo = build_topology(ch);
  for (const SmoothConfig& config : kConfigs) {
    CAPTURE(std::string(config.name));
    CorrectionOptions co;
    co.method = CorrectionMethod::Smooth;
    co.mu = mu;
    co.constraint = config.constraint;
    co.weighting = config.weighting;
    co.follow_bend = config.bend;
    SkinningOptions so;
    so.method = config.base;
    const Skinner skinner(ch, so);
    const VolumeCorrector corrector(ch, topo, co);
    EvaluatorOptions eo;
    eo.oracle = true;
    eo.skinner = &skinner;
    FrameEvaluator eval(ch, topo, &corrector, eo);
    for (size_t clip = 0; clip < std::max<size_t>(1, ch.clips.size()); ++clip) {
      const Clip* c = ch.clips.empty() ? nullptr : &ch.clips[clip];
      const auto times = c ? frame_times(c->start, c->end, 30) : std::vector<double>{0.0};
      for (size_t k = 0; k < times.size(); ++k) {
        FrameRow row;
        eval.evaluate(c, times[k], row);
        for (const ComponentRow& r : eval.components()) {
          if (r.skip == CorrectionSkip::TooLarge || r.skip == CorrectionSkip::SignFlip) continue;
          const double err = std::abs(r.exact / r.target - 1);
          worst = std::max(worst, err);
          if (!(err < 1e-12)) {
            CAPTURE(k);
            CHECK(err < 1e-12);
          }
        }
      }
    }
  }
  return worst;
}

BakeSummary bake_quality(const std::string& file, const std::string& dir, CorrectionOptions co,
                         SkinningMethod base = SkinningMethod::Lbs) {
  BakeOptions opt;
  opt.output_dir = test::scratch_dir(dir);
  opt.format = OutputFormat::None;
  opt.quality = true;
  opt.correction = co;
  opt.skinning.method = base;
  return bake(load_character(test::testdata(file)), opt);
}

CorrectionOptions smooth(VolumeConstraint constraint, double mu = 10) {
  CorrectionOptions co;
  co.method = CorrectionMethod::Smooth;
  co.constraint = constraint;
  co.mu = mu;
  return co;
}

}  // namespace

TEST_CASE("smooth correction is exact (CGAL, 1e-12) on the bundled characters, every base and constraint") {
  for (const char* f : {"elbow.gltf", "twist.glb", "arm.glb", "creature.gltf", "features/morph.gltf",
                        "features/two_skins.gltf", "features/hierarchy.gltf"}) {
    CAPTURE(std::string(f));
    MESSAGE(f << ": worst |V_exact / V_target - 1| = " << check_smooth_exact(load_character(test::testdata(f)), 10));
  }
}

TEST_CASE("smooth correction is exact on CesiumMan and Fox with the region constraint") {
  if (!test::shared_assets_available("smooth correction on the Khronos characters")) return;
  for (const char* f : {"CesiumMan/glTF-Binary/CesiumMan.glb", "Fox/glTF-Binary/Fox.glb"}) {
    CAPTURE(std::string(f));
    const Character ch = load_character(test::asset(f));
    const Topology topo = build_topology(ch);
    const VolumeCorrector corrector(ch, topo, smooth(VolumeConstraint::Region));
    EvaluatorOptions eo;
    eo.oracle = true;
    FrameEvaluator eval(ch, topo, &corrector, eo);
    for (const Clip& c : ch.clips)
      for (double t : frame_times(c.start, c.end, 10)) {
        FrameRow row;
        eval.evaluate(&c, t, row);
        for (const ComponentRow& r : eval.components()) CHECK(std::abs(r.exact / r.target - 1) < 1e-12);
      }
  }
}

TEST_CASE("smooth correction moves only vertices with gamma > 0 and along the normals") {
  const BakeSummary s = bake_quality("elbow.gltf", "smooth_local", smooth(VolumeConstraint::Part));
  const FrameRow& last = s.rows.back();
  REQUIRE(last.has_quality);
  // Along the plain LBS normals: no sliding.
  CHECK(last.quality.tangential < 1e-9);
  // On the joint: the axis method's share, within a few percent.
  CHECK(last.quality.share > 0.95);
  // Smoother than the normal method with the same weighting.
  CorrectionOptions normal;
  normal.method = CorrectionMethod::Normal;
  const BakeSummary n = bake_quality("elbow.gltf", "smooth_vs_normal", normal);
  CHECK(last.quality.roughness < n.rows.back().quality.roughness);
  MESSAGE("elbow at 120 deg: smooth roughness " << last.quality.roughness << " vs normal "
                                                << n.rows.back().quality.roughness);
}

TEST_CASE("region constraint: a limb with one joint bent and one straight puts (almost) nothing on the straight one") {
  const BakeSummary region = bake_quality("arm.glb", "arm_region", smooth(VolumeConstraint::Region));
  const BakeSummary part = bake_quality("arm.glb", "arm_part", smooth(VolumeConstraint::Part));
  // At 80 degrees (the last frame): below 5 degrees every joint counts as straight.
  const double idle_region = region.rows.back().quality.idle, idle_part = part.rows.back().quality.idle;
  MESSAGE("arm, elbow bent 80 deg: idle share of |u| part " << idle_part << ", region " << idle_region);
  CHECK(idle_region <= 0.05);
  CHECK(idle_part > 0.2);  // one constraint per part spreads it onto the wrist
  for (const FrameRow& r : region.rows) CHECK(std::abs(r.corrected_drift) < 1e-13);
}

TEST_CASE("smooth correction widens to the whole part instead of folding the twisted waist") {
  const BakeSummary s = bake_quality("twist.glb", "smooth_twist", smooth(VolumeConstraint::Part));
  bool widened = false;
  for (const std::string& w : s.warnings) widened |= w.find("would have folded") != std::string::npos;
  CHECK(widened);
  double inversions = 0;
  for (size_t k = 0; k + 1 < s.rows.size(); ++k) inversions += s.rows[k].quality.new_inversions;
  CHECK(inversions == 0);
  for (const FrameRow& r : s.rows) CHECK(std::abs(r.corrected_drift) < 1e-13);
  // Gradually: the band keeps what it can take, so no frame jumps when the
  // twist crosses the band's limit (all-or-nothing widening jumped 5.7 % of the
  // diagonal there). The last frame, a 180-degree twist, collapses the waist to
  // its axis and is left out.
  double pop = 0;
  for (size_t k = 1; k + 1 < s.rows.size(); ++k) pop = std::max(pop, s.rows[k].quality.pop);
  MESSAGE("twist: largest pop before the last frame " << pop);
  CHECK(pop < 0.01);
}

TEST_CASE("painted weights: vertices painted 0 do not move, COLOR_0.r reads the same paint") {
  const Character ch = load_character(test::testdata("features/painted.gltf"));
  const Topology topo = build_topology(ch);
  CorrectionOptions co;
  co.method = CorrectionMethod::Normal;
  co.weighting = Weighting::Attribute;
  const VolumeCorrector painted(ch, topo, co);
  co.gamma_attribute = "COLOR_0.r";
  const VolumeCorrector red(ch, topo, co);
  CHECK(painted.gamma() == red.gamma());
  co.weighting = Weighting::JointTimesAttribute;
  const VolumeCorrector both(ch, topo, co);
  co.weighting = Weighting::Joint;
  const VolumeCorrector joint(ch, topo, co);
  for (size_t w = 0; w < painted.gamma().size(); ++w) CHECK(both.gamma()[w] == joint.gamma()[w] * painted.gamma()[w]);

  FrameEvaluator plain(ch, topo, nullptr), corrected(ch, topo, &painted);
  FrameRow a, b;
  plain.evaluate(&ch.clips[0], 1.0, a);
  corrected.evaluate(&ch.clips[0], 1.0, b);
  CHECK(std::abs(b.corrected_drift) < 1e-13);
  size_t moved_unpainted = 0, moved = 0;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const bool differs = plain.positions()[v * 3] != corrected.positions()[v * 3] ||
                         plain.positions()[v * 3 + 1] != corrected.positions()[v * 3 + 1] ||
                         plain.positions()[v * 3 + 2] != corrected.positions()[v * 3 + 2];
    moved += differs;
    if (ch.rest_positions[v * 3 + 1] <= 0) moved_unpainted += differs;
  }
  CHECK(moved > 0);
  CHECK(moved_unpainted == 0);

  co.weighting = Weighting::Attribute;
  co.gamma_attribute = "NO_SUCH_ATTRIBUTE";
  CHECK_THROWS_WITH_AS(VolumeCorrector(ch, topo, co), doctest::Contains("NO_SUCH_ATTRIBUTE"), InputError);
  co.gamma_attribute = "COLOR_0";  // VEC3: a channel is needed
  CHECK_THROWS_WITH_AS(VolumeCorrector(ch, topo, co), doctest::Contains("COLOR_0.r"), InputError);
}

TEST_CASE("base skinnings under the correction: DQS and CoR keep the twisted waist, the correction keeps it exact") {
  const Character ch = load_character(test::testdata("twist.glb"));
  const Topology topo = build_topology(ch);
  for (SkinningMethod m : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
    SkinningOptions so;
    so.method = m;
    const Skinner skinner(ch, so);
    const VolumeCorrector corrector(ch, topo, smooth(VolumeConstraint::Region));
    EvaluatorOptions eo;
    eo.skinner = &skinner;
    FrameEvaluator eval(ch, topo, &corrector, eo);
    FrameRow row;
    eval.evaluate(&ch.clips[0], 2.0 / 3.0, row);  // 120 degrees
    // Ring 20 (x = 1) is vertices 500..523: its radius about the x axis.
    double radius = 0;
    for (uint32_t v = 500; v < 524; ++v)
      radius += std::hypot(eval.positions()[v * 3 + 1], eval.positions()[v * 3 + 2]) / 24;
    MESSAGE((m == SkinningMethod::Dqs ? "DQS" : "CoR") << " + smooth: waist radius at 120 deg " << radius
                                                       << " (rest 0.25, LBS 0.125)");
    CHECK(radius >= 0.22);
    CHECK(std::abs(row.corrected_drift) < 1e-13);
  }
}

namespace {

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64_decode(const std::string& in) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : in) {
    const char* p = std::strchr(kBase64, c);
    if (c == '=' || !p || !c) break;
    acc = (acc << 6) | uint32_t(p - kBase64), bits += 6;
    if (bits >= 8) out.push_back(char((acc >> (bits -= 8)) & 0xff));
  }
  return out;
}

std::string base64_encode(const std::string& in) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (unsigned char c : in) {
    acc = (acc << 8) | c, bits += 8;
    while (bits >= 6) out.push_back(kBase64[(acc >> (bits -= 6)) & 63]);
  }
  if (bits) out.push_back(kBase64[(acc << (6 - bits)) & 63]);
  while (out.size() % 4) out.push_back('=');
  return out;
}

}  // namespace

TEST_CASE("painted weights outside [0, 1] are clamped with a warning naming the attribute, not silently") {
  json doc = json::parse(read_file(test::testdata("features/painted.gltf")));
  // The painted floats: make the first one -0.5 and the second 3.
  std::string& uri = doc["buffers"][0]["uri"].get_ref<std::string&>();
  const std::string prefix = "data:application/octet-stream;base64,";
  std::string bytes = base64_decode(uri.substr(prefix.size()));
  const json& acc = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["_VOLSKIN_GAMMA"].get<int>()];
  const json& view = doc["bufferViews"][acc["bufferView"].get<int>()];
  const size_t at = view.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0));
  const float values[2] = {-0.5f, 3.0f};
  std::memcpy(&bytes[at], values, sizeof values);
  uri = prefix + base64_encode(bytes);
  const std::string dir = test::scratch_dir("painted_outside");
  std::ofstream(dir + "/painted.gltf") << doc.dump();
  const Character ch = load_character(dir + "/painted.gltf");
  const Topology topo = build_topology(ch);
  CorrectionOptions co;
  co.method = CorrectionMethod::Normal;
  co.weighting = Weighting::Attribute;
  const VolumeCorrector painted(ch, topo, co);
  bool said = false;
  for (const std::string& w : painted.warnings())
    said |= w.find("2 vertices have _VOLSKIN_GAMMA outside [0, 1]") != std::string::npos && w.find("clamped") != std::string::npos;
  CHECK(said);
  for (double g : painted.gamma()) CHECK((g >= 0 && g <= 1));
}
