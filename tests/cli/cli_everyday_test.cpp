// The CLI day to day: suggestions for misspelled flags, quiet levels, the
// summary in percent, several inputs and every clip in one run, info as JSON
// and as a summary, OBJ materials, the rig's names and clips.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/gltf.h"
#include "volskin/report.h"

namespace fs = std::filesystem;

namespace {

std::string elbow() { return "\"" + test::testdata("elbow.gltf") + "\""; }

size_t lines_starting(const std::string& text, const std::string& prefix) {
  size_t n = text.rfind(prefix, 0) == 0;
  for (size_t at = text.find("\n" + prefix); at != std::string::npos; at = text.find("\n" + prefix, at + 1)) ++n;
  return n;
}

// The lines of `text` that start with `prefix`, joined.
std::string lines_of(const std::string& text, const std::string& prefix) {
  std::string out;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    if (text.compare(at, prefix.size(), prefix) == 0) out += text.substr(at, end - at + 1);
    at = end + 1;
  }
  return out;
}

}  // namespace

TEST_CASE("CLI: a misspelled flag gets a suggestion, an unknown command names itself, a missing -o is named") {
  std::string out;
  CHECK(test::run_cli("bake " + elbow() + " -o x --fromat obj", &out) == 2);
  CHECK(out.find("unknown option '--fromat'") != std::string::npos);
  CHECK(out.find("did you mean --format?") != std::string::npos);
  CHECK(test::run_cli("diff a b --tolerance-positon 1", &out) == 2);
  CHECK(out.find("did you mean --tolerance-position?") != std::string::npos);
  CHECK(test::run_cli("frobnicate", &out) == 2);
  CHECK(out.find("unknown command 'frobnicate'") != std::string::npos);
  CHECK(out.find("bake, diff, info") != std::string::npos);
  CHECK(test::run_cli("bkae " + elbow(), &out) == 2);
  CHECK(out.find("did you mean bake?") != std::string::npos);
  CHECK(test::run_cli("bake " + elbow(), &out) == 2);
  CHECK(out.find("-o: an output folder is required") != std::string::npos);
  CHECK(test::run_cli("bake --help", &out) == 0);
  CHECK(out.find("REQUIRED") != std::string::npos);
  CHECK(out.find("--frames") != std::string::npos);
}

TEST_CASE("CLI: -q hides progress and the summary but not warnings, -qq and --quiet-warnings hide those too") {
  const std::string creature = "\"" + test::testdata("creature.gltf") + "\"";
  const std::string dir = test::scratch_dir("cli_quiet");
  std::string out;
  // --no-close-holes: the creature's open part is then left open, with a warning.
  REQUIRE(test::run_cli("bake " + creature + " --force --format none --no-close-holes -o \"" + dir + "\"", &out) == 0);
  CHECK(lines_starting(out, "warning: open component") == 1);
  CHECK(lines_starting(out, "baked 61 frames") == 1);
  REQUIRE(test::run_cli("bake " + creature + " --force --format none --no-close-holes -q -o \"" + dir + "\"", &out) == 0);
  CHECK(lines_starting(out, "warning: open component") == 1);
  CHECK(out.find("baked") == std::string::npos);
  for (const char* flags : {"-qq", "-q -q", "-q --quiet-warnings"}) {
    CAPTURE(flags);
    REQUIRE(test::run_cli("bake " + creature + " --force --format none " + flags + " -o \"" + dir + "\"", &out) == 0);
    CHECK(out.empty());
  }
  // Warnings come before the frames: before the summary line.
  REQUIRE(test::run_cli("bake " + creature + " --force --format none -o \"" + dir + "\"", &out) == 0);
  CHECK(out.find("warning:") < out.find("baked"));
}

TEST_CASE("CLI: progress on a terminal shows the percentage and an ETA") {
  if (std::system("script --version > /dev/null 2>&1") != 0) {
    MESSAGE("SKIPPED: no script(1) to give the bake a terminal");
    return;
  }
  const std::string dir = test::scratch_dir("cli_progress");
  const std::string cmd = std::string("script -qec '\"") + VOLSKIN_CLI + "\" bake " + elbow() + " --force --oracle off -o \"" +
                          dir + "\"' /dev/null > \"" + dir + "/../cli_progress.txt\"";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string out = volskin::read_file(dir + "/../cli_progress.txt");
  CHECK(out.find("frame 31/31 (100 %)") != std::string::npos);
  CHECK(out.find("frames/s") != std::string::npos);
}

TEST_CASE("CLI: the summary gives drifts in percent, and no corrected figure without a correction") {
  const std::string dir = test::scratch_dir("cli_summary");
  std::string out;
  // 4.13 %: the elbow's loss under plain LBS (the default CoR base loses less).
  REQUIRE(test::run_cli("bake " + elbow() + " --force --skinning lbs -o \"" + dir + "\"", &out) == 0);
  CHECK(out.find("max |drift| skinned 4.13 %, corrected") != std::string::npos);
  REQUIRE(test::run_cli("bake " + elbow() + " --force --skinning lbs --correction none -o \"" + dir + "\"", &out) == 0);
  CHECK(out.find("max |drift| 4.13 % (plain skinning)") != std::string::npos);
  CHECK(out.find("corrected") == std::string::npos);
  REQUIRE(test::run_cli("bake " + elbow() + " --force --frames 5:9 -o \"" + dir + "\"", &out) == 0);
  CHECK(out.find("baked 5 frames of 'bend' (frames 5-9)") != std::string::npos);
}

TEST_CASE("CLI: several inputs bake into one subfolder each, and a bad one does not stop the others") {
  const std::string dir = test::scratch_dir("cli_many");
  std::string out;
  const std::string inputs = elbow() + " \"" + test::testdata("creature.gltf") + "\" \"" + test::testdata("bad/nan_ibm.gltf") +
                             "\" \"" + test::testdata("features/morph.gltf") + "\"";
  CHECK(test::run_cli("bake " + inputs + " -o \"" + dir + "\" --oracle off --quiet-warnings", &out) == 2);
  CHECK(out.find("nan_ibm.gltf") != std::string::npos);
  for (const char* sub : {"elbow", "creature", "morph"}) {
    CAPTURE(sub);
    CHECK(volskin::read_report(dir + "/" + sub + "/volume.csv").size() > 1);
    CHECK(fs::exists(dir + "/" + sub + "/frame_0000.obj"));
  }
  CHECK_FALSE(fs::exists(dir + "/nan_ibm"));
  CHECK(lines_starting(out, "elbow.gltf: baked 31 frames") == 1);
  CHECK(lines_starting(out, "creature.gltf: baked 61 frames") == 1);
  // One report file cannot hold several bakes.
  CHECK(test::run_cli("bake " + elbow() + " " + elbow() + " -o \"" + dir + "\" --force --report x.csv", &out) == 2);
  CHECK(out.find("--report") != std::string::npos);
  // The same stem twice: unique folders.
  CHECK(test::run_cli("bake " + elbow() + " " + elbow() + " -o \"" + test::scratch_dir("cli_many_same") + "\" -qq") == 0);
  CHECK(fs::exists(test::scratch_path("cli_many_same") + "/elbow_2/volume.csv"));
}

TEST_CASE("CLI: --animation all bakes every clip into a folder named after it, one summary line each") {
  // multi_anim.gltf with clip names that are not file names.
  const std::string dir = test::scratch_dir("cli_all");
  nlohmann::json j = nlohmann::json::parse(volskin::read_file(test::testdata("features/multi_anim.gltf")));
  j["animations"][0]["name"] = "idle/loop";
  j["animations"][1]["name"] = "idle loop";
  std::ofstream(dir + "/clips.gltf") << j.dump();
  std::string out;
  REQUIRE(test::run_cli("bake \"" + dir + "/clips.gltf\" --animation all -o \"" + dir + "/out\" --quiet-warnings", &out) == 0);
  CHECK(fs::exists(dir + "/out/idle_loop/volume.csv"));
  CHECK(fs::exists(dir + "/out/idle_loop_2/volume.csv"));
  CHECK(lines_starting(out, "'idle/loop': baked") == 1);
  CHECK(lines_starting(out, "'idle loop': baked") == 1);
  // --check with every clip: each against the golden's folder of the same name.
  CHECK(test::run_cli("bake \"" + dir + "/clips.gltf\" --animation all -o \"" + dir + "/again\" -qq --check \"" + dir + "/out\"") == 0);
  CHECK(test::run_cli("bake \"" + dir + "/clips.gltf\" --animation all -o \"" + dir + "/again\" --force -qq --fps 10 --check \"" +
                      dir + "/out\"") == 1);
}

TEST_CASE("CLI info --json holds the same content as the text, --summary a few lines, both the extent") {
  std::string text, js, summary;
  // --no-close-holes: the creature's nearly-closed part counted open (by default it is capped).
  std::string capped;
  REQUIRE(test::run_cli("info \"" + test::testdata("creature.gltf") + "\"", &capped) == 0);
  CHECK(capped.find("components: 3 (3 closed)") != std::string::npos);
  REQUIRE(test::run_cli("info --no-close-holes \"" + test::testdata("creature.gltf") + "\"", &text) == 0);
  REQUIRE(test::run_cli("info --no-close-holes --json \"" + test::testdata("creature.gltf") + "\"", &js) == 0);
  REQUIRE(test::run_cli("info --no-close-holes --summary \"" + test::testdata("creature.gltf") + "\"", &summary) == 0);
  const nlohmann::json j = nlohmann::json::parse(js);
  CHECK(j["components"].size() == 3);
  CHECK(j["closed_components"] == 2);
  CHECK(text.find("components: 3 (2 closed)") != std::string::npos);
  CHECK(j["animations"][0]["name"] == "wag");
  CHECK(j["extent"]["diagonal"].get<double>() > 0);
  char diag[64];
  std::snprintf(diag, sizeof diag, "diagonal %.6g", j["extent"]["diagonal"].get<double>());
  CHECK(text.find(diag) != std::string::npos);
  CHECK(summary.find(diag) != std::string::npos);
  CHECK(std::count(summary.begin(), summary.end(), '\n') <= 6);
  CHECK(summary.find("3 (2 closed, 1 open)") != std::string::npos);
  CHECK(test::run_cli("info --json --summary \"" + test::testdata("creature.gltf") + "\"") == 2);
}

TEST_CASE("CLI: OBJ frames carry materials (mtllib, usemtl, the .mtl and its texture), coordinates and faces unchanged") {
  const std::string dir = test::scratch_dir("cli_mtl");
  nlohmann::json j = nlohmann::json::parse(volskin::read_file(test::testdata("elbow.gltf")));
  j["materials"] = {{{"name", "skin tone"},
                     {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.5, 0.25, 0.5}}, {"baseColorTexture", {{"index", 0}}}}}}};
  j["textures"] = {{{"source", 0}}};
  j["images"] = {{{"uri", "tex.png"}}};
  j["meshes"][0]["primitives"][0]["material"] = 0;
  std::ofstream(dir + "/elbow.gltf") << j.dump();
  fs::copy(test::testdata("elbow.bin"), dir + "/elbow.bin");
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not decoded by volskin";
  volskin::write_file_atomic(dir + "/tex.png", png);
  REQUIRE(test::run_cli("bake \"" + dir + "/elbow.gltf\" -qq -o \"" + dir + "/out\"") == 0);
  REQUIRE(test::run_cli("bake " + elbow() + " -qq -o \"" + dir + "/plain\"") == 0);
  const std::string mtl = volskin::read_file(dir + "/out/materials.mtl");
  CHECK(mtl.find("newmtl skin_tone\nKd 0.8 0.5 0.25\nd 0.5\nmap_Kd texture_0.png\n") != std::string::npos);
  CHECK(volskin::read_file(dir + "/out/texture_0.png") == png);
  const std::string obj = volskin::read_file(dir + "/out/frame_0010.obj");
  const std::string plain = volskin::read_file(dir + "/plain/frame_0010.obj");
  CHECK(lines_starting(obj, "mtllib materials.mtl") == 1);
  CHECK(lines_starting(obj, "usemtl skin_tone") == 1);
  CHECK(lines_starting(obj, "o elbow_mesh") == 1);
  CHECK(lines_starting(obj, "g elbow_mesh_primitive_0") == 1);
  for (const char* p : {"v ", "vn ", "vt ", "f "}) {
    CAPTURE(p);
    CHECK(lines_of(obj, p) == lines_of(plain, p));
  }
  // Without materials: groups but no mtllib.
  CHECK(lines_starting(plain, "mtllib") == 0);
  CHECK(lines_starting(plain, "o elbow_mesh") == 1);
  CHECK_FALSE(fs::exists(dir + "/plain/materials.mtl"));
  // A re-bake with --force leaves no stale materials behind.
  REQUIRE(test::run_cli("bake " + elbow() + " -qq --force -o \"" + dir + "/out\"") == 0);
  CHECK_FALSE(fs::exists(dir + "/out/materials.mtl"));
  CHECK_FALSE(fs::exists(dir + "/out/texture_0.png"));
}

TEST_CASE("CLI --format rig: names as the input, --rig-clips baked keeps only the corrected clip") {
  const std::string in = test::testdata("features/multi_anim.gltf");
  const std::string all = test::scratch_dir("cli_rig_all"), baked = test::scratch_dir("cli_rig_baked");
  std::string out;
  REQUIRE(test::run_cli("bake \"" + in + "\" --format rig --animation jump --force -o \"" + all + "\"", &out) == 0);
  CHECK(out.find("only 'jump' corrected; viewers play the first, 'idle'") != std::string::npos);
  REQUIRE(test::run_cli("bake \"" + in + "\" --format rig --animation jump --rig-clips baked -q -o \"" + baked + "\"", &out) == 0);
  CHECK(out.find("viewers play") == std::string::npos);
  const volskin::Character input = volskin::load_character(in);
  const volskin::Character rig_all = volskin::load_character(all + "/multi_anim.glb");
  const volskin::Character rig_baked = volskin::load_character(baked + "/multi_anim.glb");
  CHECK(rig_all.clips.size() == 2);
  REQUIRE(rig_baked.clips.size() == 1);
  CHECK(rig_baked.clips[0].name == "jump");
  for (const volskin::Character* rig : {&rig_all, &rig_baked}) {
    REQUIRE(rig->nodes.size() == input.nodes.size());
    for (size_t n = 0; n < input.nodes.size(); ++n) CHECK(rig->nodes[n].name == input.nodes[n].name);
    CHECK(rig->mesh_names == input.mesh_names);
  }
  // Both replay the same corrected clip.
  CHECK(test::run_cli("diff \"" + all + "\" \"" + baked + "\"") == 0);
}
