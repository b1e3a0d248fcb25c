// End-to-end glTF output through the CLI: glb sequences measured as written
// (float32), rigs that replay the corrected animation, validity.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "formats/frame_files.h"
#include "mesh/exact_volume.h"
#include "output/frame_reader.h"
#include "test_support.h"
#include "volskin/diff.h"
#include "volskin/gltf.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;
using namespace volskin;

TEST_CASE("CLI --format glb: frames read back as float32 and CGAL agrees with the report exactly") {
  const std::string dir = test::scratch_dir("cli_glb");
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q -o \"" + dir + "\" --format glb") == 0);
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(ch);
  ExactVolume oracle(topo);
  std::vector<double> welded(size_t(topo.welded_count()) * 3), per(1);
  const auto rows = read_report(dir + "/volume.csv");
  REQUIRE(rows.size() == 31);
  for (const FrameRow& r : rows) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04zu.glb", r.frame);
    const ObjMesh m = read_frame(dir + name);
    REQUIRE(m.positions.size() == size_t(ch.vertex_count()) * 3);
    CHECK(m.triangles == ch.triangles);
    gather_welded(topo, m.positions.data(), welded.data());
    CHECK(oracle.compute(welded.data(), per.data()) == r.exact_volume);
    // float32 coordinates keep the corrected volume to about 1e-7.
    CHECK(std::abs(r.exact_drift) < 1e-6);
  }
}

namespace {

// Bakes `input` with `options` as OBJ frames and as a rig, replays the rig
// with volskin's own loader and no correction, and compares.
// `tag` keeps the scratch folders of tests that run in parallel apart.
void check_rig_replay(const std::string& tag, const char* input, const char* options) {
  const std::string name = input;
  CAPTURE(name);
  CAPTURE(std::string(options));
  const std::string corrected = test::scratch_dir(tag + "_obj"), rigdir = test::scratch_dir(tag + "_out"),
                    replay = test::scratch_dir(tag + "_replay"), half = test::scratch_dir(tag + "_half");
  const std::string in = test::testdata(input);
  REQUIRE(test::run_cli("bake \"" + in + "\" -q -o \"" + corrected + "\" " + options) == 0);
  REQUIRE(test::run_cli("bake \"" + in + "\" -q -o \"" + rigdir + "\" --format rig " + options) == 0);
  const std::string rig = rigdir + "/" + fs::path(input).stem().string() + ".glb";
  REQUIRE(fs::exists(rig));
  // Replay: the rig baked with volskin's own loader and no correction.
  REQUIRE(test::run_cli("bake \"" + rig + "\" -q -o \"" + replay + "\" --correction none --skinning lbs") == 0);
  DiffOptions tol;
  tol.tolerance_position = 1e-6;  // float32 of metre-sized coordinates
  tol.tolerance_volume = 1e-5;
  const DiffResult d = diff_bakes(corrected, replay, tol);
  CHECK(d.differences.empty());
  CHECK(d.frames.size() == read_report(corrected + "/volume.csv").size());
  double worst_pos = 0;
  for (const auto& f : d.frames) worst_pos = std::max(worst_pos, f.max_distance);
  CHECK(worst_pos < 1e-6);
  // Volume drift of the replay at every sampled frame, against the corrected
  // bake's target (which the corrected frames meet to ~1e-15).
  const auto want = read_report(corrected + "/volume.csv"), got = read_report(replay + "/volume.csv");
  REQUIRE(want.size() == got.size());
  double worst = 0;
  for (size_t k = 0; k < want.size(); ++k) {
    CHECK(std::abs(want[k].exact_drift) < 1e-12);
    worst = std::max(worst, std::abs(got[k].exact_volume / want[k].target_volume - 1));
  }
  CHECK(worst < 1e-5);
  // Half-way between samples the crossfaded corrections are not exact: measure how far off.
  // The true targets there come from a corrected bake of the input at 60 fps.
  const std::string half_target = test::scratch_dir(tag + "_half_target");
  REQUIRE(test::run_cli("bake \"" + rig + "\" -q -o \"" + half + "\" --correction none --skinning lbs --format none --fps 60") == 0);
  REQUIRE(test::run_cli("bake \"" + in + "\" -q -o \"" + half_target + "\" --format none --fps 60 " + options) == 0);
  const auto mid = read_report(half + "/volume.csv"), mid_target = read_report(half_target + "/volume.csv");
  REQUIRE(mid.size() == mid_target.size());
  double worst_mid = 0;
  for (size_t k = 1; k < mid.size(); k += 2) {
    const double target = mid_target[k].target_volume;
    worst_mid = std::max(worst_mid, std::abs(mid[k].exact_volume / target - 1));
  }
  MESSAGE(name << " " << std::string(options) << ": rig replay drift at samples " << worst << ", half-way between samples "
               << worst_mid << ", max position error " << worst_pos);
}

}  // namespace

TEST_CASE("CLI --format rig: the rig replays the corrected frames, within float32, at every sampled frame") {
  const std::pair<const char*, const char*> cases[] = {
      {"elbow.gltf", ""}, {"creature.gltf", ""}, {"features/morph.gltf", "--reference morphed"}};
  for (const auto& [input, options] : cases) check_rig_replay("cli_rig", input, options);
}

TEST_CASE("CLI --format rig plays any base skinning under the correction over glTF's own LBS") {
  // (Not the twist: at 180 degrees LBS's blend is singular, and no bind-space
  // delta reaches the DQS shape through it; the bake warns about those vertices.)
  const std::pair<const char*, const char*> cases[] = {{"elbow.gltf", "--skinning dqs --correction smooth"},
                                                       {"elbow.gltf", "--skinning cor --correction smooth"},
                                                       {"creature.gltf", "--skinning cor --correction smooth"}};
  for (const auto& [input, options] : cases) check_rig_replay("cli_rig_bases", input, options);
}

TEST_CASE("CLI --rig-targets: sparse targets are smaller than dense ones on the elbow") {
  const std::string sparse = test::scratch_dir("cli_rig_sparse"), dense = test::scratch_dir("cli_rig_dense");
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q -o \"" + sparse + "\" --format rig") == 0);
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q -o \"" + dense + "\" --format rig --rig-targets dense") == 0);
  const auto s = fs::file_size(sparse + "/elbow.glb"), d = fs::file_size(dense + "/elbow.glb");
  MESSAGE("elbow rig: sparse " << s << " bytes, dense " << d << " bytes");
  CHECK(s < d);
}
