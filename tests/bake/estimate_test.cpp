// What a bake will cost, before it writes: the bytes per format against what
// the bake then writes, the time measured from a sample, a dry run that
// writes nothing, the output-size guard; and the summaries' plain-LBS figure
// and clip labels.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

// Bytes of the files a bake wrote, its report and record excluded.
uint64_t written_bytes(const std::string& dir) {
  uint64_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != kReportFileName && e.path().filename() != kBakeRecordFileName)
      n += e.file_size();
  return n;
}

}  // namespace

TEST_CASE("the estimate before a bake: the bytes each format then writes, a measured time, nothing written by a dry run") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  for (const OutputFormat f : {OutputFormat::Obj, OutputFormat::Glb, OutputFormat::Rig, OutputFormat::Vat, OutputFormat::Pc2,
                               OutputFormat::Mdd}) {
    CAPTURE(int(f));
    BakeOptions opt;
    opt.format = f;
    opt.output_dir = test::scratch_path("estimate_" + std::to_string(int(f)));
    fs::remove_all(opt.output_dir);
    const BakeSummary dry = estimate_bake(ch, opt);
    CHECK_FALSE(fs::exists(opt.output_dir));  // no folder made
    CHECK(dry.rows.empty());
    CHECK(dry.frames == 31);
    CHECK(dry.closed_parts == 1);
    CHECK(dry.estimate.sampled_frames >= 1);
    CHECK(dry.estimate.frame_seconds > 0);
    CHECK(dry.estimate.seconds > 0);
    const BakeSummary s = bake(ch, opt);
    CHECK(s.estimate.bytes == dry.estimate.bytes);  // the same estimate, printed before the first frame
    const double ratio = double(dry.estimate.bytes) / double(written_bytes(opt.output_dir));
    CAPTURE(ratio);
    // OBJ and glb within 30 %; the rig (dense targets) and VAT (uncompressed
    // texels) are upper bounds, and not wildly so.
    const bool bound = f == OutputFormat::Rig || f == OutputFormat::Vat;
    CHECK(ratio > (bound ? 1.0 : 0.7));
    CHECK(ratio < (bound ? 5.0 : 1.3));
  }
}

TEST_CASE("the output-size guard: 16 GiB by default, refusing before anything is written") {
  CHECK(BakeOptions{}.max_output_bytes == uint64_t(16) << 30);
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions opt;
  opt.output_dir = test::scratch_path("estimate_guard");
  fs::remove_all(opt.output_dir);
  const uint64_t bytes = estimate_bake(ch, opt).estimate.bytes;
  opt.max_output_bytes = bytes - 1;
  CHECK_THROWS_AS(bake(ch, opt), LimitError);
  CHECK_THROWS_AS(estimate_bake(ch, opt), LimitError);  // a dry run says so too
  CHECK_FALSE(fs::exists(opt.output_dir));
  opt.max_output_bytes = bytes;
  CHECK(bake(ch, opt).frames == 31);
}

TEST_CASE("a dry run of a farm's frame list adds up its runs and writes nothing") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions opt;
  opt.output_dir = test::scratch_path("estimate_list");
  fs::remove_all(opt.output_dir);
  opt.dry_run = true;
  opt.frames = {1, 2, 3, 10, 11};
  const BakeSummary s = bake(ch, opt);
  CHECK(s.frames == 5);
  CHECK(s.closed_parts == 1);
  CHECK(s.estimate.bytes > 0);
  CHECK_FALSE(fs::exists(opt.output_dir));
}

TEST_CASE("a base other than LBS: the summary has plain LBS's loss beside the base's") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions lbs;
  lbs.format = OutputFormat::None;
  lbs.in_memory = true;
  lbs.correction.method = CorrectionMethod::None;
  const BakeSummary plain = bake(ch, lbs);
  CHECK(std::isnan(plain.max_abs_lbs_drift));  // the base is LBS: its own figure
  for (const SkinningMethod m : {SkinningMethod::Dqs, SkinningMethod::Cor}) {
    BakeOptions o = lbs;
    o.skinning.method = m;
    o.correction.method = CorrectionMethod::Smooth;
    const BakeSummary s = bake(ch, o);
    CHECK(s.max_abs_lbs_drift == doctest::Approx(plain.max_abs_skinned_drift).epsilon(1e-12));
    CHECK(s.max_abs_skinned_drift != doctest::Approx(plain.max_abs_skinned_drift).epsilon(1e-6));
  }
}

TEST_CASE("an unnamed clip is named as its folder is: animation_<i>, also for --animation") {
  nlohmann::json doc = nlohmann::json::parse(read_file(test::testdata("elbow.gltf")));
  doc["animations"][0].erase("name");
  const std::string dir = test::scratch_dir("unnamed_clip");
  fs::copy_file(test::testdata("elbow.bin"), dir + "/elbow.bin");
  write_file_atomic(dir + "/unnamed.gltf", doc.dump());
  const Character ch = load_character(dir + "/unnamed.gltf");
  CHECK(clip_label(ch, 0) == "animation_0");
  CHECK(find_clip(ch, "animation_0") == &ch.clips[0]);
  BakeOptions opt;
  opt.output_dir = dir + "/out";
  CHECK(estimate_bake(ch, opt).clip_name == "animation_0");
  const Character named = load_character(test::testdata("elbow.gltf"));
  CHECK(clip_label(named, 0) == named.clips[0].name);
}
