// Frame selection (BakeOptions first_frame/last_frame, start_time/end_time;
// --frames, --start, --end): frames keep their grid index, and a frame's
// output depends only on (input, options, k), so chunks add up to the whole.
#include <doctest/doctest.h>

#include <tiny_gltf.h>

#include <cmath>
#include <filesystem>

#include "core/file_util.h"
#include "gltf/reader.h"
#include "rig/skinning.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

BakeOptions options_for(const std::string& name, OutputFormat f) {
  BakeOptions opt;
  opt.output_dir = test::scratch_dir(name);
  opt.format = f;
  return opt;
}

BakeSummary bake_into(const Character& ch, const std::string& name, OutputFormat f, size_t first, size_t last,
                      ReferenceVolume reference = ReferenceVolume::Scaled) {
  BakeOptions opt = options_for(name, f);
  opt.first_frame = first;
  opt.last_frame = last;
  opt.reference = reference;
  opt.component_report_path = opt.output_dir + "/components.csv";
  return bake(ch, opt);
}

bool same_row(const FrameRow& a, const FrameRow& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.frame == b.frame && a.time == b.time && same(a.target_volume, b.target_volume) &&
         same(a.skinned_volume, b.skinned_volume) && same(a.corrected_volume, b.corrected_volume) &&
         same(a.exact_volume, b.exact_volume) && same(a.max_displacement, b.max_displacement);
}

}  // namespace

TEST_CASE("frames baked in chunks are the whole bake's files and rows, bit for bit") {
  const Character ch = load_character(test::testdata("creature.gltf"));
  for (ReferenceVolume ref : {ReferenceVolume::Scaled, ReferenceVolume::FirstFrame}) {
    for (OutputFormat f : {OutputFormat::Obj, OutputFormat::Glb}) {
      CAPTURE(int(f));
      CAPTURE(int(ref));
      const char* ext = f == OutputFormat::Obj ? "obj" : "glb";
      const BakeSummary whole = bake_into(ch, "sel_whole", f, 0, SIZE_MAX, ref);
      const BakeSummary a = bake_into(ch, "sel_a", f, 0, 24, ref), b = bake_into(ch, "sel_b", f, 25, 60, ref);
      REQUIRE(whole.rows.size() == 61);
      REQUIRE(a.rows.size() == 25);
      REQUIRE(b.rows.size() == 36);
      CHECK(b.first_frame == 25);
      for (size_t k = 0; k < 61; ++k) {
        CAPTURE(k);
        const FrameRow& r = k < 25 ? a.rows[k] : b.rows[k - 25];
        CHECK(same_row(r, whole.rows[k]));
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%04zu.%s", k, ext);
        CHECK(read_file(test::scratch_path(k < 25 ? "sel_a" : "sel_b") + name) == read_file(test::scratch_path("sel_whole") + name));
      }
      CHECK_FALSE(fs::exists(test::scratch_path("sel_b") + "/frame_0024." + ext));
      // The component report carries the grid index too.
      const std::string comp = read_file(test::scratch_path("sel_b") + "/components.csv");
      CHECK(comp.find("\n25,") != std::string::npos);
      CHECK(comp.find("\n0,") == std::string::npos);
    }
  }
}

TEST_CASE("frames by time select the grid frames in [start, end], bad selections are refused by name") {
  const Character ch = load_character(test::testdata("elbow.gltf"));  // 1 s at 30 fps: 31 frames
  BakeOptions opt = options_for("sel_time", OutputFormat::None);
  opt.start_time = 0.5;
  opt.end_time = 0.75;
  const BakeSummary s = bake(ch, opt);
  REQUIRE(!s.rows.empty());
  CHECK(s.rows.front().frame == 15);
  CHECK(s.rows.back().frame == 22);  // 22/30 = 0.733 <= 0.75 < 23/30
  for (const FrameRow& r : s.rows) CHECK(r.time == doctest::Approx(double(r.frame) / 30).epsilon(1e-15));
  opt.force = true;
  opt.start_time = opt.end_time = NAN;
  opt.first_frame = 40;
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("frames 0-30"), OptionError);
  opt.first_frame = 20, opt.last_frame = 10;
  CHECK_THROWS_AS(bake(ch, opt), OptionError);
  opt.first_frame = 5, opt.last_frame = 500;  // past the end stops at the end
  CHECK(bake(ch, opt).rows.back().frame == 30);
  opt.start_time = 0.1;
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("not both"), OptionError);
  opt.first_frame = 0, opt.last_frame = SIZE_MAX, opt.start_time = 0.51, opt.end_time = 0.52;  // between two frames
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("selects no frame"), OptionError);
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + opt.output_dir + "\" --force --frames 7:x", &out) == 2);
  CHECK(out.find("--frames") != std::string::npos);
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -qq -o \"" + opt.output_dir + "\" --force --frames 7") == 0);
  CHECK(read_report(opt.output_dir + "/volume.csv").size() == 1);
}

TEST_CASE("a rig of a frame selection holds targets for those frames and plays plain skinning outside them") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions opt = options_for("sel_rig", OutputFormat::Rig);
  opt.first_frame = 10;
  opt.last_frame = 20;
  const BakeSummary s = bake(ch, opt);
  const Character rig = load_character(s.output);
  REQUIRE(rig.instances.size() == 1);
  CHECK(rig.instances[0].morph_target_count == 11);
  Pose pose = make_pose(rig), plain_pose = make_pose(ch);
  std::vector<double> replay(size_t(rig.vertex_count()) * 3), plain(replay.size());
  auto play = [&](double t) {
    sample_clip(rig, &rig.clips[0], t, pose);
    evaluate_skeleton(rig, pose);
    skin_positions(rig, pose, replay.data());
    sample_clip(ch, &ch.clips[0], t, plain_pose);
    evaluate_skeleton(ch, plain_pose);
    skin_positions(ch, plain_pose, plain.data());
    double d = 0;
    for (size_t i = 0; i < plain.size(); ++i) d = std::max(d, std::abs(replay[i] - plain[i]));
    return d;
  };
  // Outside the selection and at the grid frames just outside it: uncorrected.
  for (double t : {0.0, 5 / 30.0, 9 / 30.0, 21 / 30.0, 1.0}) {
    CAPTURE(t);
    CHECK(play(t) == 0);
  }
  // Inside: the correction (frame 20 is bent far enough to move vertices).
  CHECK(play(20 / 30.0) > 1e-3);
  CHECK(std::abs(s.rows.back().corrected_drift) < 1e-9);
}
