// The evaluator's defaults are the bake's: a FrameEvaluator made from a
// character alone with default EvaluatorOptions evaluates every frame exactly
// as bake() with default BakeOptions does (the same base skinning, correction,
// close_holes and exact volume), and evaluator_options() is the one mapping
// from bake options to evaluator options.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {

struct MemoryBake {
  BakeSummary summary;
  std::map<size_t, std::vector<double>> positions;  // by grid index
};

MemoryBake bake_frames(const Character& ch, const BakeOptions& opt) {
  MemoryBake b;
  const size_t values = ch.rest_positions.size();
  b.summary = bake_to_memory(ch, opt, [&](const FrameView& f) {
    b.positions[f.index] = std::vector<double>(f.positions, f.positions + values);
  });
  return b;
}

// Equal, or both NaN (no exact volume).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Every frame the bake wrote, evaluated again by `eval` at the row's time:
// the same positions, bit for bit, and the same volumes.
void check_same_frames(const Character& ch, const MemoryBake& b, FrameEvaluator& eval) {
  const Clip* clip = find_clip(ch, "");
  REQUIRE(b.summary.rows.size() == b.positions.size());
  REQUIRE(!b.summary.rows.empty());
  for (const FrameRow& row : b.summary.rows) {
    CAPTURE(row.frame);
    FrameRow r;
    eval.evaluate(clip, row.time, r);
    CHECK(eval.positions() == b.positions.at(row.frame));
    CHECK(r.skinned_volume == row.skinned_volume);
    CHECK(r.target_volume == row.target_volume);
    CHECK(r.corrected_volume == row.corrected_volume);
    CHECK(same(r.exact_volume, row.exact_volume));
    CHECK(same(r.corrected_drift, row.corrected_drift));
  }
}

}  // namespace

TEST_CASE("EvaluatorOptions{} is evaluator_options(BakeOptions{}): the bake's defaults") {
  const EvaluatorOptions d;
  const EvaluatorOptions b = evaluator_options(BakeOptions{});
  CHECK(d.oracle == b.oracle);
  CHECK(d.oracle);  // BakeOptions::exact_check is Fast
  CHECK(d.cgal == b.cgal);
  CHECK(d.reference == b.reference);
  CHECK(d.first_frame_volumes == b.first_frame_volumes);
  CHECK(!d.quantize);
  CHECK(!b.quantize);
  CHECK(d.bind_deltas == b.bind_deltas);
  CHECK(d.skinner == nullptr);
  CHECK(b.skinner == nullptr);
  CHECK(d.keep_lbs == b.keep_lbs);
  CHECK(d.keep_base == b.keep_base);
  CHECK(d.skinning.method == b.skinning.method);
  CHECK(d.skinning.cor_sigma == b.skinning.cor_sigma);
  CHECK(d.skinning.cor_subdivision == b.skinning.cor_subdivision);
  CHECK(d.skinning.cor_slide == b.skinning.cor_slide);
  CHECK(d.skinning.threads == b.skinning.threads);
  const CorrectionOptions& dc = d.correction;
  const CorrectionOptions& bc = b.correction;
  CHECK(dc.method == bc.method);
  CHECK(dc.method != CorrectionMethod::None);  // the bake corrects by default
  CHECK(dc.weighting == bc.weighting);
  CHECK(dc.p == bc.p);
  CHECK(dc.q == bc.q);
  CHECK(dc.smooth_iterations == bc.smooth_iterations);
  CHECK(dc.max_change == bc.max_change);
  CHECK(dc.mu == bc.mu);
  CHECK(dc.normal_smoothing == bc.normal_smoothing);
  CHECK(dc.gamma_attribute == bc.gamma_attribute);
  CHECK(dc.constraint == bc.constraint);
  CHECK(dc.follow_bend == bc.follow_bend);
  CHECK(dc.spare_creases == bc.spare_creases);
  CHECK(dc.contact == bc.contact);
  CHECK(d.close_holes == b.close_holes);
  CHECK(d.close_holes);  // BakeOptions::close_holes
}

TEST_CASE("a default FrameEvaluator evaluates a default bake's frames, bit for bit") {
  for (const char* name : {"arm.glb", "twist.glb"}) {
    CAPTURE(name);
    const Character ch = load_character(test::testdata(name));
    BakeOptions opt;
    opt.fps = 10;
    const MemoryBake b = bake_frames(ch, opt);
    FrameEvaluator eval(ch);
    REQUIRE(eval.corrector() != nullptr);
    check_same_frames(ch, b, eval);
  }
}

TEST_CASE("FrameEvaluator(ch, evaluator_options(opt)) evaluates bake(opt)'s frames: CoR, axis, no hole closing") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions opt;
  opt.fps = 10;
  opt.threads = 2;
  opt.skinning.method = SkinningMethod::Cor;
  opt.correction.method = CorrectionMethod::Axis;
  opt.close_holes = false;
  opt.exact_check = ExactCheck::Off;
  const MemoryBake b = bake_frames(ch, opt);
  const EvaluatorOptions eo = evaluator_options(opt);
  CHECK(eo.skinning.threads == 2);
  CHECK(!eo.oracle);
  FrameEvaluator eval(ch, eo);  // builds its own CoR skinner
  check_same_frames(ch, b, eval);
}

TEST_CASE("bad calls of the evaluator and the base skinnings throw volskin::Error") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  EvaluatorOptions eo;
  eo.correction.p = -1;
  CHECK_THROWS_AS(FrameEvaluator(ch, eo), OptionError);
  eo = {};
  eo.reference = ReferenceVolume::FirstFrame;  // and no first-frame volumes
  CHECK_THROWS_WITH_AS(FrameEvaluator(ch, eo), doctest::Contains("first_frame_volumes"), OptionError);
  SkinningOptions so;
  so.cor_sigma = 0;
  CHECK_THROWS_WITH_AS(cor_centers(ch, so), doctest::Contains("skinning.cor_sigma"), OptionError);
  Pose pose = make_pose(ch);
  sample_clip(ch, find_clip(ch, ""), 0.5, pose);
  evaluate_skeleton(ch, pose);
  std::vector<double> out(ch.rest_positions.size());
  CHECK_THROWS_WITH_AS(skin_cor(ch, pose, {1, 2, 3}, out.data()), doctest::Contains("skinning.centers"), OptionError);
  CHECK_THROWS_WITH_AS(Skinner(ch, {}, std::vector<double>(out.size())), doctest::Contains("skinning.method"),
                       OptionError);
  CHECK_THROWS_WITH_AS(clip_label(ch, 99), doctest::Contains("animations[99]"), InputError);
  CHECK_THROWS_AS(find_clip(ch, "no such clip"), Error);
}
