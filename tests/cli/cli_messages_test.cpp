// What the CLI says: the cost before a bake and --dry-run, the output-size
// flag, plurals and short durations, unnamed clips, -q on every command,
// hole-closing advice with its count, and diff's pairing of frames.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }
std::string elbow() { return q(test::testdata("elbow.gltf")); }

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("CLI: a bake prints its estimated bytes and time before the frames, --dry-run only that, writing nothing") {
  const std::string dir = test::scratch_path("cli_dry_run");
  fs::remove_all(dir);
  std::string out;
  REQUIRE(test::run_cli("bake " + elbow() + " --dry-run -o " + q(dir), &out) == 0);
  CHECK(has(out, "dry run, nothing written: 31 frames of 'bend', 1 of 1 part corrected"));
  CHECK(has(out, " MiB of files and the report, about "));
  CHECK(has(out, "evaluated first)"));
  CHECK_FALSE(fs::exists(dir));
  REQUIRE(test::run_cli("bake " + elbow() + " --dry-run -q -o " + q(dir), &out) == 0);
  CHECK(out.empty());
  CHECK_FALSE(fs::exists(dir));
  // Every clip and several inputs: one line each, still nothing written.
  REQUIRE(test::run_cli("bake " + elbow() + " " + q(test::testdata("creature.gltf")) + " --dry-run --format glb -o " + q(dir), &out) == 0);
  CHECK(has(out, "elbow.gltf: dry run, nothing written: 31 frames"));
  CHECK(has(out, "creature.gltf: dry run, nothing written: 61 frames"));
  CHECK_FALSE(fs::exists(dir));
  // A real bake: the estimate with the warnings, before the summary.
  REQUIRE(test::run_cli("bake " + elbow() + " -o " + q(dir), &out) == 0);
  CHECK(has(out, "estimate: 31 frames of 'bend', about "));
  CHECK(out.find("estimate:") < out.find("baked 31 frames"));
  REQUIRE(test::run_cli("bake " + elbow() + " --force -q -o " + q(dir), &out) == 0);
  CHECK(out.empty());
  // A dry run is no task and no plan.
  CHECK(test::run_cli("plan " + elbow() + " --chunk 10 --dry-run -o " + q(dir + "_plan"), &out) == 2);
  CHECK(has(out, "--dry-run"));
}

TEST_CASE("CLI: --max-output-size takes a size with a suffix and refuses before anything is written") {
  const std::string dir = test::scratch_path("cli_max_size");
  fs::remove_all(dir);
  std::string out;
  CHECK(test::run_cli("bake " + elbow() + " --max-output-size 10K -o " + q(dir), &out) == 2);
  CHECK(has(out, "elbow.gltf"));
  CHECK(has(out, "more than the limit of 10240 bytes"));
  CHECK(has(out, "--max-output-size raises the limit"));
  CHECK_FALSE(fs::exists(dir));
  CHECK(test::run_cli("bake " + elbow() + " --max-output-size 10K --dry-run -o " + q(dir), &out) == 2);
  CHECK_FALSE(fs::exists(dir));
  CHECK(test::run_cli("bake " + elbow() + " --max-output-size 200G -q -o " + q(dir), &out) == 0);
  CHECK(test::run_cli("bake --help", &out) == 0);
  CHECK(has(out, "default 16G"));
}

TEST_CASE("CLI: one frame is 1 frame, durations under 0.01 s are < 0.01 s, plain LBS beside another base") {
  const std::string dir = test::scratch_dir("cli_plurals");
  std::string out;
  REQUIRE(test::run_cli("bake " + elbow() + " --frames 3 --format none --force -o " + q(dir), &out) == 0);
  CHECK(has(out, "baked 1 frame of 'bend' (frame 3) in "));
  CHECK_FALSE(has(out, "1 frames"));
  CHECK_FALSE(has(out, "0.00 s"));
  REQUIRE(test::run_cli("bake " + elbow() + " --skinning dqs --format none --force -o " + q(dir), &out) == 0);
  CHECK(has(out, "max |drift| skinned "));
  CHECK(has(out, " (dqs; plain LBS "));
}

TEST_CASE("CLI: an unnamed clip is animation_0 in info, in bake's messages and for --animation") {
  nlohmann::json doc = nlohmann::json::parse(volskin::read_file(test::testdata("elbow.gltf")));
  doc["animations"][0].erase("name");
  const std::string dir = test::scratch_dir("cli_unnamed");
  fs::copy_file(test::testdata("elbow.bin"), dir + "/elbow.bin");
  volskin::write_file_atomic(dir + "/unnamed.gltf", doc.dump());
  const std::string file = q(dir + "/unnamed.gltf");
  std::string out;
  REQUIRE(test::run_cli("info --summary " + file, &out) == 0);
  CHECK(has(out, "animations: 1: 0 animation_0 (unnamed) 0-1 s"));
  REQUIRE(test::run_cli("info " + file, &out) == 0);
  CHECK(has(out, "animation 0 animation_0 (unnamed): keys"));
  REQUIRE(test::run_cli("bake " + file + " --animation all --format none -o " + q(dir + "/out"), &out) == 0);
  CHECK(has(out, "'animation_0': baked 31 frames of 'animation_0'"));
  CHECK(fs::exists(dir + "/out/animation_0/volume.csv"));
  REQUIRE(test::run_cli("bake " + file + " --animation animation_0 --format none -o " + q(dir + "/one"), &out) == 0);
}

TEST_CASE("CLI: -q is quiet on every command") {
  const std::string dir = test::scratch_path("cli_quiet_all");
  fs::remove_all(dir);
  std::string out;
  REQUIRE(test::run_cli("plan " + elbow() + " --chunk 10 -q -o " + q(dir), &out) == 0);
  CHECK(out.empty());
  REQUIRE(test::run_cli("bake --task 0 " + q(dir) + " -q", &out) == 0);
  CHECK(out.empty());
  for (int t : {1, 2, 3}) REQUIRE(test::run_cli("bake --task " + std::to_string(t) + " " + q(dir) + " -q") == 0);
  REQUIRE(test::run_cli("merge " + q(dir) + " -q", &out) == 0);
  CHECK(out.empty());
  REQUIRE(test::run_cli("merge " + q(dir), &out) == 0);
  CHECK(has(out, "nothing to merge"));
  REQUIRE(test::run_cli("diff " + q(dir + "/elbow") + " " + q(dir + "/elbow") + " -q", &out) == 0);
  CHECK(out.empty());
  REQUIRE(test::run_cli("info -q " + elbow(), &out) == 0);
  CHECK(out.empty());
  CHECK(test::run_cli("info -q " + q(test::testdata("missing.gltf")), &out) == 2);
  CHECK(has(out, "missing.gltf"));  // errors are always printed
  REQUIRE(test::run_cli("plan " + elbow() + " --chunk 40 --force -o " + q(dir), &out) == 0);
  CHECK(has(out, "1 task in "));
}

TEST_CASE("CLI: hole-closing advice only where capping helps, with the count it closes") {
  const std::string dir = test::scratch_dir("cli_holes");
  const std::string creature = q(test::testdata("creature.gltf"));
  std::string out;
  REQUIRE(test::run_cli("bake " + creature + " --no-close-holes --format none --force -o " + q(dir), &out) == 0);
  CHECK(has(out, "--close-holes (the default) closes it"));
  REQUIRE(test::run_cli("info --no-close-holes " + creature, &out) == 0);
  CHECK(has(out, "1 open part closes with --close-holes"));
  REQUIRE(test::run_cli("info --no-close-holes --summary " + creature, &out) == 0);
  CHECK(has(out, "--close-holes (the default) closes 1"));
  REQUIRE(test::run_cli("info " + creature, &out) == 0);
  CHECK_FALSE(has(out, "closes"));
}

TEST_CASE("CLI: diff pairs frames by time when both sides record times, by index otherwise, and says which") {
  const std::string a = test::scratch_dir("cli_diff_time_a"), b = test::scratch_dir("cli_diff_time_b");
  std::string out;
  REQUIRE(test::run_cli("bake " + elbow() + " -q --force -o " + q(a)) == 0);
  REQUIRE(test::run_cli("bake " + elbow() + " -q --force --fps 60 -o " + q(b)) == 0);
  CHECK(test::run_cli("diff " + q(a) + " " + q(b), &out) == 1);
  CHECK(has(out, "frame count differs: 31 vs 61"));
  CHECK(has(out, "frame times differ: A every 0.0333 s (30 fps), B every 0.0167 s (60 fps); compared at the 31 common times"));
  CHECK(has(out, "only in B"));
  CHECK(has(out, "31 frames compared (A: OBJ frames; B: OBJ frames), paired by time, as both sides record frame times"));
  CHECK_FALSE(has(out, "positions differ"));  // the frames at common times are the same
  CHECK_FALSE(has(out, "volumes differ"));
  // B without its report: frame files alone record no times, so by index, said so.
  fs::remove(b + "/volume.csv");
  CHECK(test::run_cli("diff " + q(a) + " " + q(b), &out) == 1);
  CHECK(has(out, "paired by index, as B records no frame times"));
  CHECK(has(out, "positions differ"));
}
