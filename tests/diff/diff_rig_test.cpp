// Rigs are compared by replaying them (volskin's loader, the corrected clip at
// the frame times the rig records, skinned with its morph targets), against
// frames or another rig; --check validates the golden before it bakes.
#include <doctest/doctest.h>

#include <tiny_gltf.h>

#include <filesystem>

#include "formats/rig/rig_marker.h"
#include "formats/rig/rig_replay.h"
#include "gltf/model.h"
#include "gltf/reader.h"
#include "test_support.h"
#include "volskin/diff.h"
#include "volskin/report.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

std::string bake_to(const std::string& input, const std::string& name, const std::string& args) {
  const std::string dir = test::scratch_dir(name);
  std::string out;
  const int code = test::run_cli("bake \"" + input + "\" -qq --force -o \"" + dir + "\" " + args, &out);
  INFO(out);
  REQUIRE(code == 0);
  return dir;
}

}  // namespace

TEST_CASE("diff of rigs: axis vs normal correction differ, the same options agree, a rig matches its OBJ frames") {
  for (const std::string name : {"elbow.gltf", "creature.gltf"}) {
    CAPTURE(name);
    const std::string in = test::testdata(name);
    const std::string axis = bake_to(in, "drig_axis", "--format rig");
    const std::string axis2 = bake_to(in, "drig_axis2", "--format rig");
    const std::string normal = bake_to(in, "drig_normal", "--format rig --correction normal");
    const std::string obj = bake_to(in, "drig_obj", "");
    const std::string obj_normal = bake_to(in, "drig_obj_normal", "--correction normal");
    std::string out;
    CHECK(test::run_cli("diff \"" + axis + "\" \"" + normal + "\"", &out) == 1);
    CHECK(out.find("positions differ beyond tolerance") != std::string::npos);
    CHECK(out.find("nan") == std::string::npos);
    CHECK(test::run_cli("diff \"" + axis + "\" \"" + axis2 + "\"", &out) == 0);
    // The rig file alone, without its folder's report, replays the same frames.
    const std::string stem = fs::path(name).stem().string();
    CHECK(test::run_cli("diff \"" + axis + "/" + stem + ".glb\" \"" + normal + "/" + stem + ".glb\"") == 1);
    // A rig against frames: replayed frames vs frames (float32 deltas: relative tolerance).
    const DiffResult r = diff_bakes(obj, axis, DiffOptions{0, 1e-7, 1e-6});
    REQUIRE(r.positions_compared);
    CHECK(r.frames.size() == read_report(obj + "/volume.csv").size());
    MESSAGE(name << ": rig replay vs OBJ frames, worst distance " << r.frames[r.worst_frame].max_distance
                 << " (extent " << r.max_extent << ")");
    CHECK(r.within_tolerance);
    CHECK_FALSE(diff_bakes(obj_normal, axis, DiffOptions{0, 1e-7, 1e-6}).within_tolerance);
    CHECK(r.b_kind.find("rig replayed") != std::string::npos);
  }
}

TEST_CASE("the rig records its corrected clip and frame times, without them a rig replays its first clip at 30 fps") {
  const std::string dir = bake_to(test::testdata("features/multi_anim.gltf"), "drig_marker", "--format rig --animation jump --frames 3:9");
  const std::string rig = dir + "/multi_anim.glb";
  const std::shared_ptr<GltfDocument> doc = read_gltf_document(rig);
  tinygltf::Model& model = model_of(*doc);
  RigMarker m;
  REQUIRE(read_rig_marker(*doc, m));
  CHECK(m.clip == 1);
  CHECK(m.first_frame == 3);
  CHECK(m.times.size() == 7);
  const RigReplay replay(*doc, nullptr);
  REQUIRE(replay.frames().size() == 7);
  CHECK(replay.frames().begin()->first == 3);
  CHECK(replay.frames().begin()->second == m.times[0]);
  // The rig against the OBJ frames of the same selection.
  const std::string obj = bake_to(test::testdata("features/multi_anim.gltf"), "drig_marker_obj", "--animation jump --frames 3:9");
  CHECK(diff_bakes(obj, dir, DiffOptions{0, 1e-7, 1e-6}).within_tolerance);
  // Without the marker: the first animation, 30 fps, from frame 0.
  model.asset.extras = tinygltf::Value();
  const RigReplay plain(*doc, nullptr);
  CHECK(plain.frames().begin()->first == 0);
  CHECK(plain.origin().find("30 fps") != std::string::npos);
  std::map<size_t, double> csv_times = {{5, 0.25}};
  const RigReplay from_csv(*doc, &csv_times);
  CHECK(from_csv.frames() == csv_times);
}

TEST_CASE("bake --check compares a rig bake with a rig golden, and validates the golden before baking") {
  const std::string in = test::testdata("elbow.gltf");
  const std::string golden = bake_to(in, "dcheck_golden", "--format rig");
  const std::string dir = test::scratch_dir("dcheck_new");
  std::string out;
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + dir + "\" --force --format rig --correction normal --check \"" + golden + "\"", &out) == 1);
  CHECK(out.find("DIFFERENT") != std::string::npos);
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + dir + "\" --force --format rig --check \"" + golden + "\"", &out) == 0);
  // An OBJ golden against a rig bake: compared by replay, within float32.
  const std::string obj_golden = bake_to(in, "dcheck_obj_golden", "");
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + dir + "\" --force --format rig --check \"" + obj_golden +
                          "\" --tolerance-position-relative 1e-7",
                      &out) == 0);
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + dir + "\" --force --format rig --correction normal --check \"" +
                          obj_golden + "\" --tolerance-position-relative 1e-7",
                      &out) == 1);
  // A golden that does not exist, or cannot be read, stops the bake before any frame.
  const std::string fresh = test::scratch_dir("dcheck_fresh") + "/out";
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + fresh + "\" --check /nonexistent/golden", &out) == 2);
  CHECK(out.find("/nonexistent/golden") != std::string::npos);
  CHECK_FALSE(fs::exists(fresh));
  const std::string broken = test::scratch_dir("dcheck_broken");
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + fresh + "\" --check \"" + broken + "\"", &out) == 2);
  CHECK(out.find("not a volskin bake folder") != std::string::npos);
  CHECK_FALSE(fs::exists(fresh));
  // The golden as the output folder would overwrite it.
  CHECK(test::run_cli("bake \"" + in + "\" -o \"" + golden + "\" --force --check \"" + golden + "\"", &out) == 2);
  CHECK(out.find("--check") != std::string::npos);
}
