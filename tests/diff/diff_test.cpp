// volskin diff and bake --check: exit codes as diff(1), structural differences,
// tolerances, the per-frame CSV.
#include <doctest/doctest.h>

#include <filesystem>

#include "test_support.h"
#include "volskin/diff.h"
#include "volskin/errors.h"
#include "core/file_util.h"

using namespace volskin;

namespace {
std::string bake(const std::string& name, const std::string& args) {
  const std::string dir = test::scratch_dir(name);
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q --force -o \"" + dir + "\" " + args) == 0);
  return dir;
}
}  // namespace

TEST_CASE("diff: identical bakes are within tolerance, corrected vs plain differs") {
  const std::string a = bake("diff_a", ""), b = bake("diff_b", ""), plain = bake("diff_plain", "--correction none --skinning lbs");
  std::string out;
  CHECK(test::run_cli("diff \"" + a + "\" \"" + b + "\"", &out) == 0);
  CHECK(out.find("within tolerance") != std::string::npos);
  CHECK(test::run_cli("diff \"" + a + "\" \"" + plain + "\"", &out) == 1);
  CHECK(out.find("DIFFERENT") != std::string::npos);
  const DiffResult r = diff_bakes(plain, a, DiffOptions{});
  REQUIRE(r.frames.size() == 31);
  CHECK(r.frames[0].max_distance == 0);
  CHECK(r.frames[30].max_distance > 0.05);
  CHECK(r.worst_frame == 30);
  CHECK(r.frames[30].drift_difference == doctest::Approx(0.0413).epsilon(0.01));
  // Reports alone, and single frames, compare too.
  CHECK(test::run_cli("diff \"" + a + "/volume.csv\" \"" + plain + "/volume.csv\"") == 1);
  CHECK(test::run_cli("diff \"" + a + "/volume.csv\" \"" + b + "/volume.csv\"") == 0);
  CHECK(test::run_cli("diff \"" + a + "/frame_0030.obj\" \"" + plain + "/frame_0030.obj\"") == 1);
  CHECK(test::run_cli("diff \"" + a + "/frame_0000.obj\" \"" + plain + "/frame_0000.obj\"") == 0);
}

TEST_CASE("diff: tolerances decide, and the per-frame table is written") {
  const std::string a = bake("tol_a", ""), plain = bake("tol_plain", "--correction none");
  const std::string csv = test::scratch_dir("tol_csv") + "/diff.csv";
  CHECK(test::run_cli("diff \"" + a + "\" \"" + plain + "\" -q --tolerance-position 1 --tolerance-volume 0.1 --csv \"" + csv + "\"") == 0);
  const std::string table = read_file(csv);
  CHECK(table.rfind("frame,max_distance,rms_distance,volume_a,volume_b,volume_difference", 0) == 0);
  size_t lines = 0;
  for (char c : table) lines += c == '\n';
  CHECK(lines == 32);
}

TEST_CASE("diff: a different frame count, vertex count or topology is a difference") {
  const std::string a = bake("count_a", ""), b = bake("count_b", "--fps 10");
  std::string out;
  CHECK(test::run_cli("diff \"" + a + "\" \"" + b + "\"", &out) == 1);
  CHECK(out.find("frame count differs: 31 vs 11") != std::string::npos);
  const std::string creature = test::scratch_dir("count_creature");
  REQUIRE(test::run_cli("bake \"" + test::testdata("creature.gltf") + "\" -q --force -o \"" + creature + "\"") == 0);
  CHECK(test::run_cli("diff \"" + a + "/frame_0000.obj\" \"" + creature + "/frame_0000.obj\"", &out) == 1);
  CHECK(out.find("vertex count differs") != std::string::npos);
}

TEST_CASE("diff: missing or unreadable input is trouble (exit 2)") {
  std::string out;
  const std::string a = bake("trouble_a", "");
  CHECK(test::run_cli("diff \"" + a + "\" /nonexistent/bake", &out) == 2);
  CHECK(out.find("/nonexistent/bake") != std::string::npos);
  const std::string empty = test::scratch_dir("trouble_empty");
  CHECK(test::run_cli("diff \"" + a + "\" \"" + empty + "\"", &out) == 2);
  CHECK(out.find("not a volskin bake folder") != std::string::npos);
  CHECK_THROWS_AS(diff_bakes(a, empty, DiffOptions{}), InputError);
}

TEST_CASE("bake --check GOLDEN bakes and diffs in one step") {
  const std::string golden = bake("golden", "");
  const std::string dir = test::scratch_dir("rebake");
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force --check \"" + golden + "\"", &out) == 0);
  CHECK(out.find("within tolerance") != std::string::npos);
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force --correction none --check \"" + golden + "\"", &out) == 1);
}
