// The bake's notes: grouped with a count and the largest part, known before
// the first frame (on_start), a verdict when there is nothing to correct, and
// no drift figure when none is defined.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {

// `closed` unit boxes and `open` boxes missing their last face, side by side,
// all bound to one joint; the joint scales to `s` over 1 s.
Character boxes(int closed, int open, double s) {
  std::vector<double> p;
  std::vector<uint32_t> t;
  for (int i = 0; i < closed + open; ++i) {
    std::vector<double> bp;
    std::vector<uint32_t> bt;
    const double size = 1 + 0.1 * i;  // the last ones are the largest
    test::box(3.0 * i, 0, 0, 3.0 * i + size, size, size, bp, bt);
    if (i >= closed) bt.resize(bt.size() - 6);  // two triangles: one face
    for (uint32_t& v : bt) v += uint32_t(p.size() / 3);
    p.insert(p.end(), bp.begin(), bp.end());
    t.insert(t.end(), bt.begin(), bt.end());
  }
  Character ch = test::rigid_character(p, t);
  test::add_joint_clip(ch, ChannelPath::Scale, {0, 1}, {1, 1, 1, s, s, s});
  return ch;
}

BakeOptions report_only(const std::string& name) {
  BakeOptions opt;
  opt.output_dir = test::scratch_dir(name);
  opt.format = OutputFormat::None;
  opt.close_holes = false;  // these tests are about parts left open
  return opt;
}

size_t count_with(const std::vector<std::string>& lines, const std::string& what) {
  return size_t(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; }));
}

}  // namespace

TEST_CASE("warnings are grouped: one line per kind with a count and the largest part") {
  const Character ch = boxes(5, 4, 1.5);
  BakeOptions opt = report_only("warn_grouped");
  const BakeSummary s = bake(ch, opt);
  CHECK(count_with(s.warnings, "open") == 1);
  CHECK(count_with(s.warnings, "4 open parts left uncorrected") == 1);
  CHECK(count_with(s.warnings, "part 8") == 1);  // the largest open box
  CHECK(count_with(s.warnings, "--close-holes (the default) closes them all") == 1);
  CHECK(count_with(s.warnings, "5 parts rigidly bound to one joint: plain skinning keeps their volume") == 1);
  CHECK(count_with(s.warnings, "gamma = 0") == 0);  // said once, as "rigidly bound"
  // Every closed part is rigid: nothing to correct, said before the frames.
  CHECK(s.verdict.find("every closed part is rigidly bound") != std::string::npos);
  CHECK(s.early_warnings == s.warnings.size());
  // And indeed the drift of plain skinning is zero: the joint scale scales the target.
  CHECK(s.max_abs_skinned_drift < 1e-12);
  // With --close-holes the open boxes are capped, and the hint goes.
  opt.close_holes = true;
  opt.force = true;
  const BakeSummary capped = bake(ch, opt);
  CHECK(count_with(capped.warnings, "4 parts: holes capped with 8 virtual triangles") == 1);
  CHECK(count_with(capped.warnings, "--close-holes") == 1);  // the capped note, no advice
  CHECK(count_with(capped.warnings, "closes") == 0);
}

TEST_CASE("hole-closing advice only where capping closes parts, with the count it closes") {
  // Two boxes missing a face (capping closes them) and a flat strip of 4 quads,
  // as SimpleSkin's (capped on both sides it becomes non-manifold: it cannot).
  std::vector<double> p;
  std::vector<uint32_t> t;
  for (int i = 0; i < 2; ++i) {
    std::vector<double> bp;
    std::vector<uint32_t> bt;
    test::box(3.0 * i, 0, 0, 3.0 * i + 1, 1, 1, bp, bt);
    bt.resize(bt.size() - 6);
    for (uint32_t& v : bt) v += uint32_t(p.size() / 3);
    p.insert(p.end(), bp.begin(), bp.end());
    t.insert(t.end(), bt.begin(), bt.end());
  }
  const uint32_t s0 = uint32_t(p.size() / 3);
  std::vector<uint32_t> strip;
  for (uint32_t i = 0; i < 5; ++i) p.insert(p.end(), {9.0 + i, 0, 0, 9.0 + i, 1, 0});
  for (uint32_t i = 0; i < 4; ++i) strip.insert(strip.end(), {2 * i, 2 * i + 2, 2 * i + 3, 2 * i, 2 * i + 3, 2 * i + 1});
  for (uint32_t v : strip) t.push_back(s0 + v);
  Character ch = test::rigid_character(p, t);
  test::add_joint_clip(ch, ChannelPath::Scale, {0, 1}, {1, 1, 1, 1.5, 1.5, 1.5});
  BakeOptions opt = report_only("warn_holes_count");
  const BakeSummary s = bake(ch, opt);
  CHECK(count_with(s.warnings, "3 open parts") == 1);
  CHECK(count_with(s.warnings, "--close-holes (the default) closes 2 of them") == 1);
  // The sheet alone: nothing to advise.
  std::vector<double> sp(p.end() - 30, p.end());
  Character sheet = test::rigid_character(sp, strip);
  test::add_joint_clip(sheet, ChannelPath::Scale, {0, 1}, {1, 1, 1, 1.5, 1.5, 1.5});
  opt.force = true;
  const BakeSummary flat = bake(sheet, opt);
  CHECK(count_with(flat.warnings, "open component") == 1);
  CHECK(count_with(flat.warnings, "--close-holes") == 0);
}

TEST_CASE("a part rigidly bound to one joint needs correcting where the target does not scale with the joint") {
  const Character ch = boxes(3, 0, 0.8);
  BakeOptions opt = report_only("warn_rigid_bind");
  opt.reference = ReferenceVolume::Bind;
  const BakeSummary s = bake(ch, opt);
  CHECK(s.verdict.empty());
  CHECK(count_with(s.warnings, "rigidly bound to one joint") == 0);
  CHECK(count_with(s.warnings, "3 parts: joint weighting gives gamma = 0 on every vertex") == 1);
  CHECK(std::abs(s.max_abs_drift) < 1e-12);
}

TEST_CASE("per-frame notes are summarised at the end, one line per reason over every part") {
  const Character ch = boxes(3, 0, 0.2);  // volume 0.008 of the bind volume: beyond --max-change
  BakeOptions opt = report_only("warn_skips");
  opt.reference = ReferenceVolume::Bind;
  opt.correction.weighting = Weighting::Uniform;
  const BakeSummary s = bake(ch, opt);
  REQUIRE(s.warnings.size() > s.early_warnings);
  const std::vector<std::string> late(s.warnings.begin() + long(s.early_warnings), s.warnings.end());
  CHECK(late.size() == 1);
  CHECK(count_with(late, "3 parts in") == 1);
  CHECK(count_with(late, "beyond --max-change; left uncorrected") == 1);
}

TEST_CASE("on_start sees the rest-time warnings and the verdict before the first frame") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  BakeOptions opt = report_only("warn_on_start");
  size_t calls = 0, frames_done_at_start = 99, warnings_at_start = 0;
  size_t done_so_far = 0;
  opt.on_start = [&](const BakeSummary& s) {
    ++calls;
    frames_done_at_start = done_so_far;
    warnings_at_start = s.warnings.size();
    CHECK(s.frames == 61);
    CHECK(s.clip_name == "wag");
  };
  const BakeSummary s = bake(ch, opt, [&](size_t done, size_t) { done_so_far = done; });
  CHECK(calls == 1);
  CHECK(frames_done_at_start == 0);
  CHECK(warnings_at_start == s.early_warnings);
  CHECK(count_with(s.warnings, "open component") == 1);
  CHECK(s.verdict.empty());
  CHECK(s.measured_frames == 61);
}

TEST_CASE("no closed part: a verdict up front and no drift figure") {
  const Character ch = boxes(0, 2, 1.5);
  BakeOptions opt = report_only("warn_no_closed");
  const BakeSummary s = bake(ch, opt);
  CHECK(s.verdict.find("no closed part") != std::string::npos);
  CHECK(s.measured_frames == 0);
  if (!test::shared_assets_available("the summary of SimpleSkin")) return;
  std::string out;
  REQUIRE(test::run_cli("bake \"" + test::asset("SimpleSkin/glTF/SimpleSkin.gltf") + "\" --format none -o \"" +
                            test::scratch_dir("warn_simpleskin") + "\"",
                        &out) == 0);
  CHECK(out.find("note: no closed part") != std::string::npos);
  CHECK(out.find("drift undefined (no closed part)") != std::string::npos);
  CHECK(out.find("skinned 0,") == std::string::npos);
}
