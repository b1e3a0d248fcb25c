// The Baker: set up once, run many times; its runs are bake()'s bakes, bit
// for bit, whatever the order of the runs.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/baker.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {

// The same double, NaN included.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// The report's numbers of a bake, compared exactly.
void check_same_rows(const BakeSummary& a, const BakeSummary& b) {
  REQUIRE(a.rows.size() == b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    CHECK(a.rows[i].frame == b.rows[i].frame);
    CHECK(a.rows[i].time == b.rows[i].time);
    CHECK(same(a.rows[i].corrected_volume, b.rows[i].corrected_volume));
    CHECK(same(a.rows[i].skinned_volume, b.rows[i].skinned_volume));
    CHECK(same(a.rows[i].exact_volume, b.rows[i].exact_volume));
    CHECK(same(a.rows[i].max_displacement, b.rows[i].max_displacement));
  }
}

std::vector<std::vector<double>> frames_of(const Baker& baker, const FrameSelection& s, BakeSummary& summary) {
  std::vector<std::vector<double>> frames;
  summary = baker.run_to_memory(s, [&](const FrameView& f) {
    frames.emplace_back(f.positions, f.positions + 3 * baker.character().vertex_count());
  });
  return frames;
}

}  // namespace

TEST_CASE("a Baker's runs are bake()'s bakes, clip after clip, in any order") {
  const Character ch = load_character(test::testdata("features/multi_anim.gltf"));
  REQUIRE(ch.clips.size() >= 2);
  BakeOptions model;
  model.skinning.method = SkinningMethod::Cor;  // a set-up worth sharing: the CoR centres
  model.threads = 2;
  const Baker baker(ch, model);
  CHECK(baker.set_up().parts == baker.topology().components.size());
  for (size_t order = 0; order < 2; ++order)
    for (size_t c = 0; c < ch.clips.size(); ++c) {
      const size_t clip = order == 0 ? c : ch.clips.size() - 1 - c;
      FrameSelection s;
      s.animation = std::to_string(clip);
      s.fps = 12;
      BakeSummary run;
      const std::vector<std::vector<double>> frames = frames_of(baker, s, run);
      BakeOptions one_off = model;
      static_cast<FrameSelection&>(one_off) = s;
      std::vector<std::vector<double>> expected;
      const BakeSummary alone = bake_to_memory(ch, one_off, [&](const FrameView& f) {
        expected.emplace_back(f.positions, f.positions + 3 * ch.vertex_count());
      });
      CHECK(run.clip_name == alone.clip_name);
      CHECK(run.warnings == alone.warnings);
      CHECK(run.verdict == alone.verdict);
      check_same_rows(run, alone);
      CHECK(frames == expected);
    }
}

TEST_CASE("a Baker bakes a frame list into a folder as bake() does, file for file") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("baker_frame_list");
  BakeOptions o;
  o.frames = parse_frame_spec("2-4,7-11:2,15");
  o.output_dir = dir + "/one_off";
  const BakeSummary one_off = bake(ch, o);
  const Baker baker(ch, o);
  OutputOptions out = o;
  out.output_dir = dir + "/baker";
  const BakeSummary run = baker.run(o, out);
  check_same_rows(one_off, run);
  CHECK(run.frames == o.frames.size());
  for (size_t k : o.frames) {
    const std::string name = "/frame_" + std::string(k < 10 ? "000" : "00") + std::to_string(k) + ".obj";
    CHECK(read_file(dir + "/one_off" + name) == read_file(dir + "/baker" + name));
  }
  CHECK(read_file(dir + "/one_off/volume.csv") == read_file(dir + "/baker/volume.csv"));
}

TEST_CASE("a Baker checks its model options when it is built, its runs' options when they run") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  ModelOptions bad;
  bad.correction.p = -1;
  CHECK_THROWS_AS(Baker(ch, bad), OptionError);
  WorkLimits limits;
  limits.max_frames = 0;
  CHECK_THROWS_AS(Baker(ch, ModelOptions{}, limits), OptionError);
  const Baker baker(ch, ModelOptions{});
  FrameSelection s;
  s.fps = -3;
  OutputOptions out;
  out.in_memory = true;
  out.format = OutputFormat::None;
  CHECK_THROWS_AS(baker.run(s, out), OptionError);
  s.fps = 30;
  s.animation = "no such clip";
  CHECK_THROWS_AS(baker.run(s, out), InputError);
  limits.max_frames = 3;  // the run's grid against the Baker's limits
  const Baker limited(ch, ModelOptions{}, limits);
  CHECK_THROWS_AS(limited.run(FrameSelection{}, out), LimitError);
}
