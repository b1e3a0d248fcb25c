// What a bake writes and reads (issue 21): OBJ textures only real images from
// the input's folder, --force removes only what volskin wrote, no output over
// an input, and the bounds of the options and of the work.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }
std::string elbow() { return q(test::testdata("elbow.gltf")); }

const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + "not decoded by volskin";

// elbow.gltf and its .bin in `dir`, its material's base colour the image `uri`.
void textured_elbow(const std::string& dir, const std::string& uri, const std::string& name = "elbow.gltf") {
  json j = json::parse(volskin::read_file(test::testdata("elbow.gltf")));
  j["materials"] = {{{"name", "skin"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  j["textures"] = {{{"source", 0}}};
  j["images"] = {{{"uri", uri}}};
  j["meshes"][0]["primitives"][0]["material"] = 0;
  std::ofstream(dir + "/" + name) << j.dump();
  if (!fs::exists(dir + "/elbow.bin")) fs::copy(test::testdata("elbow.bin"), dir + "/elbow.bin");
}

bool has_texture(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("texture_", 0) == 0) return true;
  return false;
}

}  // namespace

TEST_CASE("OBJ textures: only real images from the input's folder or below, others left out with a warning (F21)") {
  const std::string base = test::scratch_dir("obj_texture_escape");
  const std::string dir = base + "/in";
  fs::create_directories(dir + "/maps");
  volskin::write_file_atomic(base + "/secret.png", kPng);
  volskin::write_file_atomic(dir + "/notes.txt", "not an image");
  volskin::write_file_atomic(dir + "/maps/skin.png", kPng);
  for (const std::string uri : {"../secret.png", "/etc/passwd", "%2Fetc%2Fpasswd", "..%2Fsecret.png", "elbow.bin",
                                "notes.txt"}) {
    CAPTURE(uri);
    textured_elbow(dir, uri);
    std::string out;
    CHECK(test::run_cli("bake " + q(dir + "/elbow.gltf") + " -q --frames 0 -o " + q(base + "/out") + " --force", &out) == 0);
    CHECK_MESSAGE(out.find("images[0]") != std::string::npos, out);
    CHECK_FALSE(has_texture(base + "/out"));
  }
  textured_elbow(dir, "maps/skin.png");  // below the input's folder: copied
  REQUIRE(test::run_cli("bake " + q(dir + "/elbow.gltf") + " -qq --frames 0 -o " + q(base + "/out") + " --force") == 0);
  CHECK(volskin::read_file(base + "/out/texture_0.png") == kPng);
}

TEST_CASE("--force removes only the files an earlier bake wrote, never the user's or an input (F22)") {
  const std::string dir = test::scratch_dir("force_record");
  REQUIRE(test::run_cli("bake " + elbow() + " -qq -o " + q(dir)) == 0);
  REQUIRE(fs::exists(dir + "/frame_0010.obj"));
  REQUIRE(fs::exists(dir + "/.volskin-bake.json"));
  for (const char* mine : {"frame_notes.txt", "frame_9999.obj", "texture_mine.png", "materials.mtl.bak"})
    volskin::write_file_atomic(dir + "/" + mine, "the user's");
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --force --frames 0:1 -o " + q(dir)) == 0);
  CHECK_FALSE(fs::exists(dir + "/frame_0010.obj"));  // the earlier bake's
  CHECK(fs::exists(dir + "/frame_0001.obj"));
  for (const char* mine : {"frame_notes.txt", "frame_9999.obj", "texture_mine.png", "materials.mtl.bak"})
    CHECK_MESSAGE(volskin::read_file(dir + "/" + mine) == "the user's", mine);
  // The input's own folder: its texture texture_0.jpg is not this bake's (glb frames) and stays.
  const std::string in = test::scratch_dir("force_input_folder");
  const std::string jpeg = std::string("\xff\xd8\xff\xe0", 4) + "a jpeg";
  volskin::write_file_atomic(in + "/texture_0.jpg", jpeg);
  textured_elbow(in, "texture_0.jpg");
  volskin::write_file_atomic(in + "/frame_0000.obj", "the user's");
  std::string out;
  CHECK_MESSAGE(test::run_cli("bake " + q(in + "/elbow.gltf") + " -qq --format glb --frames 0:2 --force -o " + q(in), &out) == 0, out);
  CHECK(volskin::read_file(in + "/texture_0.jpg") == jpeg);
  CHECK(volskin::read_file(in + "/frame_0000.obj") == "the user's");
  CHECK(fs::exists(in + "/elbow.gltf"));
  CHECK(fs::exists(in + "/frame_0002.glb"));
}

TEST_CASE("an output file that would be an input file is exit 2, the input untouched (F27)") {
  const std::string dir = test::scratch_dir("output_is_input");
  const std::string arm = volskin::read_file(test::testdata("arm.glb"));
  struct Case {
    const char* input;
    const char* args;
  };
  for (const Case& c : {Case{"arm.glb", "--format rig"}, Case{"mesh.glb", "--format vat"},
                        Case{"frame_0000.glb", "--format glb"}, Case{"volume.csv.glb", "--format none --report {}"}}) {
    CAPTURE(c.input);
    const std::string input = dir + "/" + c.input;
    volskin::write_file_atomic(input, arm);
    std::string args = c.args;
    if (const size_t at = args.find("{}"); at != std::string::npos) args.replace(at, 2, q(input));
    std::string out;
    CHECK(test::run_cli("bake " + q(input) + " " + args + " --force -o " + q(dir), &out) == 2);
    CHECK_MESSAGE(out.find("overwrite") != std::string::npos, out);
    CHECK(volskin::read_file(input) == arm);
    fs::remove(input);
  }
  // Through another name for the folder (a link): compared as files, not names.
  volskin::write_file_atomic(dir + "/arm.glb", arm);
  fs::create_directory_symlink(dir, dir + "_link");
  CHECK(test::run_cli("bake " + q(dir + "/arm.glb") + " --format rig --force -o " + q(dir + "_link")) == 2);
  fs::remove(dir + "_link");
  CHECK(volskin::read_file(dir + "/arm.glb") == arm);
}

TEST_CASE("--normal-smoothing is bounded as --smooth is, --start/--end nan are refused (F23, F24)") {
  const std::string dir = test::scratch_dir("option_bounds");
  for (const char* bad : {"--normal-smoothing 1000000000", "--normal-smoothing -1", "--start nan", "--end nan",
                          "--start NaN --end 1"}) {
    CAPTURE(bad);
    std::string out;
    CHECK(test::run_cli("bake " + elbow() + " -q --format none -o " + q(dir) + " --force " + bad, &out) == 2);
    CHECK(out.find(std::string(bad).substr(0, std::string(bad).find(' '))) != std::string::npos);
  }
  CHECK(test::run_cli("bake " + elbow() + " -qq --format none -o " + q(dir) + " --force --normal-smoothing 1000 --oracle off") == 0);
}

namespace {

// interp_linear.gltf (8 vertices) with its skinned node instanced `copies` times.
std::string crowd(size_t copies) {
  json doc = json::parse(volskin::read_file(test::testdata("features/interp_linear.gltf")));
  for (size_t i = 1; i < copies; ++i) {
    doc["nodes"].push_back(doc["nodes"][0]);
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size() - 1);
  }
  return doc.dump();
}

}  // namespace

TEST_CASE("instancing: a small mesh skinned 84 times bakes with the defaults, the vertices in all are bounded first (F26)") {
  const std::string dir = test::scratch_dir("instancing_work");
  volskin::write_file_atomic(dir + "/skeletons.gltf", crowd(84));  // as RecursiveSkeletons: a ratio of 84
  std::string out;
  CHECK_MESSAGE(test::run_cli("bake " + q(dir + "/skeletons.gltf") + " -qq --format none --oracle off -o " + q(dir + "/out"), &out) == 0,
                out);
  CHECK(test::run_cli("bake " + q(dir + "/skeletons.gltf") + " -q --format none --max-vertices 600 -o " + q(dir + "/out2"), &out) == 2);
  CHECK(out.find("672 vertices in all") != std::string::npos);
  CHECK(out.find("--max-vertices raises the limit") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out2"));
  CHECK(test::run_cli("info --max-vertices 600 " + q(dir + "/skeletons.gltf"), &out) == 2);
  // Refused from the counts, before an instance is built.
  CHECK_THROWS_WITH_AS(volskin::load_character_from_memory(crowd(4095), "crowd.gltf", {30000}),
                       doctest::Contains("32760 vertices in all"), volskin::LimitError);
  CHECK(volskin::load_character_from_memory(crowd(4095), "crowd.gltf", {32760}).vertex_count() == 32760);
  // Past 65,536 vertices in all the ratio counts again: 8,193 instances of 8 vertices.
  volskin::write_file_atomic(dir + "/crowd.gltf", crowd(8193));
  CHECK(test::run_cli("bake " + q(dir + "/crowd.gltf") + " -q --format none -o " + q(dir + "/out3"), &out) == 2);
  CHECK(out.find("8193 times over") != std::string::npos);
  CHECK(out.find("--max-instancing raises the limit") != std::string::npos);
  CHECK(test::run_cli("info " + q(dir + "/crowd.gltf"), &out) == 2);
}

TEST_CASE("diff reads a VAT folder's normals.exr, and refuses a glb frame with bytes past its GLB length") {
  const std::string a = test::scratch_dir("diff_vat_normals"), b = test::scratch_dir("diff_vat_normals_b");
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --format vat --oracle off -o " + q(a)) == 0);
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --format vat --oracle off -o " + q(b) + " --force") == 0);
  std::string out;
  REQUIRE(test::run_cli("diff " + q(a) + " " + q(b) + " --tolerance-position 0 --tolerance-volume 0", &out) == 0);
  const std::string normals = volskin::read_file(b + "/normals.exr");
  volskin::write_file_atomic(b + "/normals.exr", normals.substr(0, normals.size() / 2));
  CHECK(test::run_cli("diff " + q(a) + " " + q(b), &out) == 2);
  CHECK_MESSAGE(out.find("normals.exr") != std::string::npos, out);
  fs::remove(b + "/normals.exr");
  CHECK(test::run_cli("diff " + q(a) + " " + q(b), &out) == 2);
  CHECK_MESSAGE(out.find("normals.exr") != std::string::npos, out);

  const std::string g = test::scratch_dir("diff_glb_trailing"), h = test::scratch_dir("diff_glb_trailing_b");
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --format glb --frames 0:1 --oracle off -o " + q(g)) == 0);
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --format glb --frames 0:1 --oracle off -o " + q(h)) == 0);
  volskin::write_file_atomic(h + "/frame_0001.glb", volskin::read_file(h + "/frame_0001.glb") + std::string(24, '\0'));
  CHECK(test::run_cli("diff " + q(g) + " " + q(h) + " --tolerance-position 0 --tolerance-volume 0", &out) == 2);
  CHECK_MESSAGE(out.find("frame_0001.glb") != std::string::npos, out);
}

TEST_CASE("SIGTERM during the rest-time set-up (here CoR's centres, ~17 s) ends the bake at once: 130, nothing written (F23)") {
  if (!test::shared_assets_available("SIGTERM during set-up")) return;
  const std::string dir = test::scratch_dir("signal_setup");
  for (const char* task : {"", "--task"}) {
    CAPTURE(task);
    std::string cmd;
    const std::string input = q(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
    const std::string slow = " --skinning cor --cor-subdivision 0.008 --frames 0 --oracle off --format none";
    if (*task) {
      REQUIRE(test::run_cli("plan " + input + " -o " + q(dir + "/farm") + " --chunk 5 --force" + slow) == 0);
      cmd = "bake --task 0 " + q(dir + "/farm");
    } else {
      cmd = "bake " + input + " -o " + q(dir + "/out") + slow;
    }
    std::string out;
    const int rc = test::run_cli(cmd + " 2>&1 & pid=$!; " + test::kWaitForSignalHandlers +
                                     "sleep 0.5; kill -TERM $pid; wait $pid", &out);
    CHECK_MESSAGE(rc == (*task ? 75 : 130), out);
    // Ended by the handler, not after the set-up by the bake's own check ("no report was written").
    CHECK_MESSAGE(out.find(*task ? "volskin: interrupted (worth retrying: exit 75)\n" : "volskin: interrupted\n") !=
                      std::string::npos,
                  out);
    CHECK(out.find("no report was written") == std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/out/volume.csv"));
  }
}

TEST_CASE("--animation takes a list of clips: each into its folder, one rig of those clips, an empty name refused") {
  if (!test::shared_assets_available("a list of the Fox's clips")) return;
  const std::string fox = q(test::asset("Fox/glTF-Binary/Fox.glb"));
  const std::string dir = test::scratch_dir("cli_animation_list");
  std::string out;
  REQUIRE(test::run_cli("bake " + fox + " --animation Run,1 --format rig --fps 10 --oracle off -o " + q(dir), &out) == 0);
  CHECK(fs::exists(fs::path(dir) / "Run" / "volume.csv"));
  CHECK(fs::exists(fs::path(dir) / "Walk" / "volume.csv"));  // clip 1 by index
  CHECK_FALSE(fs::exists(fs::path(dir) / "Survey"));
  const std::string glb = volskin::read_file((fs::path(dir) / "Fox.glb").string());
  REQUIRE(glb.size() > 20);
  const uint32_t json_bytes = uint32_t(uint8_t(glb[12])) | uint32_t(uint8_t(glb[13])) << 8 |
                              uint32_t(uint8_t(glb[14])) << 16 | uint32_t(uint8_t(glb[15])) << 24;
  const json rig = json::parse(glb.substr(20, json_bytes));
  CHECK(rig["asset"]["extras"]["volskin"]["clips"].size() == 2);  // the two corrected clips recorded
  CHECK(out.find("rig of 2 clips") != std::string::npos);
  const std::string bad = test::scratch_dir("cli_animation_list_bad");
  CHECK(test::run_cli("bake " + fox + " --animation Run,,Walk --oracle off -o " + q(bad), &out) == 2);
  CHECK(out.find("empty name") != std::string::npos);
  CHECK(test::run_cli("bake " + fox + " --animation Run,Jump --oracle off -o " + q(bad), &out) != 0);
  CHECK(out.find("Jump") != std::string::npos);
}
