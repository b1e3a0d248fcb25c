// Lean outputs: one rig for every clip (each clip driven by its own weights
// channels, replayed by diff from the clip's folder), rigs without the
// targets of frames that correct nothing and with normalised weights, and glb
// frames that share one copy of each image.
#include <doctest/doctest.h>

#include <tiny_gltf.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "../cli/farm_cli_support.h"
#include "core/file_util.h"
#include "formats/rig/rig_marker.h"
#include "gltf/accessor.h"
#include "gltf/model.h"
#include "gltf/reader.h"
#include "output/bake_folder.h"
#include "test_support.h"
#include "volskin/diff.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }

std::string bake_to(const std::string& input, const std::string& name, const std::string& args) {
  const std::string dir = test::scratch_dir(name);
  std::string out;
  const int code = test::run_cli("bake " + q(input) + " -qq --force -o " + q(dir) + " " + args, &out);
  INFO(out);
  REQUIRE(code == 0);
  return dir;
}

tinygltf::Model model_at(const std::string& path) {
  tinygltf::Model m;
  read_gltf_model(path, m);
  return m;
}

size_t weights_channels(const tinygltf::Animation& a) {
  size_t n = 0;
  for (const auto& c : a.channels) n += c.target_path == "weights";
  return n;
}

// The glTF-Validator's test of a vertex's weights (float32 sum within 2e-7 per weight).
bool normalised(const std::vector<double>& w, size_t v) {
  float sum = 0;
  size_t n = 0;
  for (size_t c = 0; c < 4; ++c)
    if (w[v * 4 + c] != 0) {
      sum += float(w[v * 4 + c]);
      ++n;
    }
  return std::abs(double(sum) - 1) <= double(n) * 2e-7;
}

}  // namespace

// elbow.gltf with a second animation, a copy of its first: the same frames,
// so one set of targets that both clips' channels drive.
std::string elbow_two_clips() {
  tinygltf::Model m = model_at(test::testdata("elbow.gltf"));
  m.animations.push_back(m.animations[0]);
  m.animations.back().name = "bend_again";
  const std::string path = test::scratch_dir("lean_elbow_two") + "/elbow2.glb";
  tinygltf::TinyGLTF w;
  REQUIRE(w.WriteGltfSceneToFile(&m, path, true, true, false, true));
  return path;
}

TEST_CASE("rig of every clip: one glb, each clip replays its own corrected frames from its folder") {
  const std::string in = elbow_two_clips();
  const std::string dir = bake_to(in, "lean_clips_rig", "--format rig --animation all --fps 10");
  const std::string rig = dir + "/elbow2.glb";
  REQUIRE(fs::exists(rig));
  const std::shared_ptr<GltfDocument> doc = read_gltf_document(rig);
  const tinygltf::Model& m = model_of(*doc);
  RigMarker marker;
  REQUIRE(read_rig_marker(*doc, marker));
  REQUIRE(marker.clips.size() == 2);
  REQUIRE(m.animations.size() == 2);
  for (size_t c = 0; c < marker.clips.size(); ++c) {
    const RigMarkerClip& clip = marker.clips[c];
    CAPTURE(clip.folder);
    CHECK(clip.clip == int(c));
    CHECK(weights_channels(m.animations[c]) == 1);  // every clip drives the targets itself
    CHECK(fs::exists(dir + "/" + clip.folder + "/volume.csv"));
    CHECK_FALSE(fs::exists(dir + "/" + clip.folder + "/elbow2.glb"));
    // The clip's folder against the OBJ frames of that clip: the rig replayed with its channel.
    const std::string obj = bake_to(in, "lean_clips_obj_" + std::to_string(c), "--fps 10 --animation " + std::to_string(c));
    const DiffResult r = diff_bakes(obj, dir + "/" + clip.folder, DiffOptions{0, 1e-7, 1e-6});
    CHECK(r.positions_compared);
    CHECK(r.b_kind.find("rig replayed") != std::string::npos);
    CHECK(r.within_tolerance);
    // Plain skinning differs: the comparison has teeth.
    const std::string plain = bake_to(in, "lean_clips_plain", "--fps 10 --correction none --animation " + std::to_string(c));
    CHECK_FALSE(diff_bakes(plain, dir + "/" + clip.folder, DiffOptions{0, 1e-7, 1e-6}).within_tolerance);
  }
  // The clips' frames coincide: one target per distinct frame, shared by both channels.
  const tinygltf::Model one = model_at(bake_to(in, "lean_clips_one", "--format rig --fps 10") + "/elbow2.glb");
  CHECK(m.meshes[0].primitives[0].targets.size() == one.meshes[0].primitives[0].targets.size());
  CHECK(m.meshes[0].primitives[0].targets.size() <= marker.clips[0].times.size());
  // --check against itself passes, clip by clip.
  std::string out;
  CHECK(test::run_cli("bake " + q(in) + " -o " + q(test::scratch_dir("lean_clips_rig2")) +
                          " --format rig --animation all --fps 10 --check " + q(dir), &out) == 0);
  CHECK(out.find("rig of 2 clips") != std::string::npos);
}

TEST_CASE("rig of every clip on a farm: the merge assembles the same bytes as one machine") {
  const std::string in = elbow_two_clips();
  const std::string farm = test::scratch_dir("lean_clips_farm");
  const std::string opts = "--format rig --animation all --fps 10 --oracle off";
  test::run_farm_tasks(farm, test::plan_farm(q(in), farm, 4, opts + " --frames 1-7"));
  std::string out;
  REQUIRE(test::run_cli("merge " + q(farm), &out) == 0);
  const std::string one = bake_to(in, "lean_clips_farm_one", opts + " --frames 1:7");
  REQUIRE(fs::exists(farm + "/elbow2/elbow2.glb"));
  CHECK(read_file(farm + "/elbow2/elbow2.glb") == read_file(one + "/elbow2.glb"));
  for (const char* clip : {"bend", "bend_again"}) {
    CAPTURE(clip);
    CHECK(read_file(farm + "/elbow2/" + clip + "/volume.csv") == read_file(one + "/" + clip + "/volume.csv"));
    CHECK(list_frame_files(farm + "/elbow2/" + clip, {".rigdelta"}).empty());
  }
  // A second merge leaves it as it is.
  CHECK(test::run_cli("merge " + q(farm), &out) == 0);
  CHECK(read_file(farm + "/elbow2/elbow2.glb") == read_file(one + "/elbow2.glb"));
}

TEST_CASE("rig of every clip with nothing to correct in any (multi_anim.gltf: translations only)") {
  const std::string in = test::testdata("features/multi_anim.gltf");
  const std::string dir = bake_to(in, "lean_clips_none", "--format rig --animation all --fps 10");
  const tinygltf::Model m = model_at(dir + "/multi_anim.glb"), input = model_at(in);
  CHECK(m.meshes[0].primitives[0].targets.size() == input.meshes[0].primitives[0].targets.size());
  REQUIRE(m.animations.size() == input.animations.size());
  for (const auto& a : m.animations) CHECK(weights_channels(a) == 0);
}

TEST_CASE("rig of every clip: the Fox's size, sparse and dense") {
  if (!test::shared_assets_available("the Fox's rig of every clip")) return;
  const std::string in = test::asset("Fox/glTF-Binary/Fox.glb");
  for (const char* storage : {"sparse", "dense", "smallest"}) {
    const std::string dir = bake_to(in, std::string("lean_fox_") + storage,
                                    std::string("--format rig --animation all --oracle off --rig-targets ") + storage);
    const tinygltf::Model m = model_at(dir + "/Fox.glb");
    CHECK(m.animations.size() == 3);
    for (const auto& a : m.animations) CHECK(weights_channels(a) == 1);
    std::cout << "Fox rig of 3 clips at 30 fps, " << storage << ": " << fs::file_size(dir + "/Fox.glb") << " bytes, "
              << m.meshes[0].primitives[0].targets.size() << " targets (input "
              << fs::file_size(in) << " bytes)\n";
  }
}

TEST_CASE("rig with nothing to correct is the input plus nothing: no targets, no weights channel") {
  const std::string in = test::testdata("elbow.gltf");
  const std::string dir = bake_to(in, "lean_rig_none", "--format rig --correction none");
  const tinygltf::Model m = model_at(dir + "/elbow.glb"), input = model_at(in);
  REQUIRE(m.meshes.size() == input.meshes.size());
  for (size_t i = 0; i < m.meshes.size(); ++i)
    for (size_t p = 0; p < m.meshes[i].primitives.size(); ++p)
      CHECK(m.meshes[i].primitives[p].targets.size() == input.meshes[i].primitives[p].targets.size());
  REQUIRE(m.animations.size() == input.animations.size());
  for (size_t a = 0; a < m.animations.size(); ++a) {
    CHECK(m.animations[a].channels.size() == input.animations[a].channels.size());
    CHECK(weights_channels(m.animations[a]) == weights_channels(input.animations[a]));
  }
  // A corrected bake of the same file does add them (the test can fail).
  const tinygltf::Model corrected = model_at(bake_to(in, "lean_rig_some", "--format rig") + "/elbow.glb");
  CHECK(corrected.meshes[0].primitives[0].targets.size() > 0);
}

TEST_CASE("rig writes normalised skin weights where the input's are not (unnormalized.gltf)") {
  const std::string in = test::testdata("features/unnormalized.gltf");
  const tinygltf::Model input = model_at(in);
  const int w_in = input.meshes[0].primitives[0].attributes.at("WEIGHTS_0");
  const std::vector<double> before = read_accessor(input, w_in, in, "WEIGHTS_0").values;
  size_t bad = 0;
  for (size_t v = 0; v < before.size() / 4; ++v) bad += !normalised(before, v);
  REQUIRE(bad > 0);  // the input has weights the validator refuses
  const std::string rig = bake_to(in, "lean_rig_weights", "--format rig") + "/unnormalized.glb";
  const tinygltf::Model m = model_at(rig);
  const std::vector<double> after =
      read_accessor(m, m.meshes[0].primitives[0].attributes.at("WEIGHTS_0"), rig, "WEIGHTS_0").values;
  REQUIRE(after.size() == before.size());
  for (size_t v = 0; v < after.size() / 4; ++v) {
    CAPTURE(v);
    CHECK(normalised(after, v));
    double sum = 0;
    for (size_t c = 0; c < 4; ++c) sum += before[v * 4 + c];
    for (size_t c = 0; c < 4; ++c) CHECK(after[v * 4 + c] == doctest::Approx(before[v * 4 + c] / sum).epsilon(1e-6));
  }
  // Normalised input weights are left as they were (the same accessor).
  const std::string elbow = bake_to(test::testdata("elbow.gltf"), "lean_rig_weights_ok", "--format rig") + "/elbow.glb";
  const tinygltf::Model e = model_at(elbow), e_in = model_at(test::testdata("elbow.gltf"));
  CHECK(e.meshes[0].primitives[0].attributes.at("WEIGHTS_0") == e_in.meshes[0].primitives[0].attributes.at("WEIGHTS_0"));
}

TEST_CASE("glb frames share one copy of each image by default, --embed-images embeds it in every frame") {
  if (!test::shared_assets_available("glb frames' shared images (CesiumMan)")) return;
  const std::string in = test::asset("CesiumMan/glTF/CesiumMan.gltf");
  const std::string shared = bake_to(in, "lean_glb_shared", "--format glb --frames 0:2 --oracle off");
  const std::string embedded = bake_to(in, "lean_glb_embedded", "--format glb --frames 0:2 --oracle off --embed-images");
  const tinygltf::Model m = model_at(shared + "/frame_0000.glb");
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].bufferView == -1);
  CHECK(m.images[0].uri == "texture_0.jpg");
  REQUIRE(fs::exists(shared + "/texture_0.jpg"));
  const std::string image = read_file(shared + "/texture_0.jpg");
  const tinygltf::Model e = model_at(embedded + "/frame_0000.glb");
  REQUIRE(e.images.size() == 1);
  CHECK(e.images[0].bufferView >= 0);
  CHECK_FALSE(fs::exists(embedded + "/texture_0.jpg"));
  const auto lean = fs::file_size(shared + "/frame_0001.glb"), fat = fs::file_size(embedded + "/frame_0001.glb");
  CHECK(fat >= lean + image.size());
  std::cout << "CesiumMan glb frame: " << fat << " bytes with the image embedded, " << lean
            << " bytes sharing it (image " << image.size() << " bytes, written once)\n";
  // The frames themselves are the same shapes.
  CHECK(diff_bakes(shared, embedded, DiffOptions{}).within_tolerance);
}
