// The farm's files are not trusted (issue 21): manifest folders stay under the
// plan's folder, the header's options are those `plan` accepts, an input
// edited between tasks is refused, and merge checks every chunk frame before
// it moves any, and finishes a merge that was cut short.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#include "core/file_util.h"
#include "farm_cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }
std::string elbow() { return q(test::testdata("elbow.gltf")); }

size_t plan(const std::string& inputs, const std::string& farm, size_t chunk, const std::string& extra = "") {
  return test::plan_farm(inputs, farm, chunk, extra);
}

void run_tasks(const std::string& farm, size_t tasks) { test::run_farm_tasks(farm, tasks); }

std::vector<json> manifest_lines(const std::string& farm) {
  const std::string text = volskin::read_file(farm + "/plan.jsonl");
  std::vector<json> lines;
  for (size_t from = 0; from < text.size(); from = text.find('\n', from) + 1)
    lines.push_back(json::parse(text.substr(from, text.find('\n', from) - from)));
  return lines;
}

void write_manifest(const std::string& farm, const std::vector<json>& lines) {
  std::string text;
  for (const json& l : lines) text += l.dump() + "\n";
  volskin::write_file_atomic(farm + "/plan.jsonl", text);
}

// `bake --task 0` and `merge` of the plan with line `line` changed by `edit`: both exit 2 naming `expect`.
void check_refused(const std::string& farm, size_t line, const std::function<void(json&)>& edit, const std::string& expect) {
  std::vector<json> lines = manifest_lines(farm);
  edit(lines[line]);
  write_manifest(farm, lines);
  std::string out;
  CHECK(test::run_cli("bake -q --task 0 " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find(expect) != std::string::npos, out);
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find(expect) != std::string::npos, out);
}

size_t count_files(const std::string& dir) {
  size_t n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("farm files: a manifest's folder outside the plan's folder, or through a link, is exit 2 naming the line (F14)") {
  const std::string base = test::scratch_dir("farm_escape");
  const std::string farm = base + "/farm", victim = base + "/victim";
  plan(elbow(), farm, 30, "--fps 24");
  const std::vector<json> good = manifest_lines(farm);
  fs::create_directories(victim);
  volskin::write_file_atomic(victim + "/frame_0000.obj", "the victim's");
  for (const std::string& folder : {std::string("../victim"), victim, std::string("elbow/../../victim"),
                                    std::string("a\0b", 3), std::string(5000, 'x')}) {
    CAPTURE(folder.size());
    check_refused(farm, 1, [&](json& l) { l["folder"] = folder; }, "plan.jsonl: line 2: 'folder'");
    write_manifest(farm, good);
  }
  CHECK(volskin::read_file(victim + "/frame_0000.obj") == "the victim's");
  CHECK(count_files(victim) == 1);
  // A link planted at the bake folder or at its chunks/.
  fs::create_directory_symlink(victim, farm + "/elbow");
  std::string out;
  CHECK(test::run_cli("bake -q --task 0 " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find("line 2") != std::string::npos, out);
  fs::remove(farm + "/elbow");
  fs::create_directories(farm + "/elbow");
  fs::create_directory_symlink(victim, farm + "/elbow/chunks");
  CHECK(test::run_cli("bake -q --task 0 " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find("symbolic link") != std::string::npos, out);
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK(count_files(victim) == 1);
}

TEST_CASE("farm files: the header's options are checked as plan checks them, its format is known (F15)") {
  const std::string base = test::scratch_dir("farm_header");
  const std::string farm = base + "/farm";
  plan(elbow(), farm, 30, "--fps 24");
  const std::vector<json> good = manifest_lines(farm);
  for (const std::string& arg : {"--report-components=" + base + "/x.csv", "--report=" + base + "/r.csv",
                                 std::string("--output=/tmp"), std::string("--force=true"), std::string("stray.gltf"),
                                 std::string("--format=glb"), std::string("--fps=0")}) {
    CAPTURE(arg);
    check_refused(farm, 0, [&](json& l) { l["bake_args"].push_back(arg); }, "plan.jsonl: line 1: bake_args");
    write_manifest(farm, good);
  }
  CHECK_FALSE(fs::exists(base + "/x.csv"));
  CHECK_FALSE(fs::exists(base + "/r.csv"));
  check_refused(farm, 0, [](json& l) { l["format"] = "zip"; }, "line 1: 'format' is zip");
  CHECK(count_files(farm + "/elbow") == 0);
}

TEST_CASE("farm files: an input changed since the plan is exit 2 for its task and the merge (F16)") {
  const std::string dir = test::scratch_dir("farm_changed");
  fs::copy(test::testdata("elbow.gltf"), dir + "/elbow.gltf");
  fs::copy(test::testdata("elbow.bin"), dir + "/elbow.bin");
  const size_t tasks = plan(q(dir + "/elbow.gltf"), dir + "/farm", 10, "--fps 24");
  REQUIRE(tasks == 3);
  std::string out;
  REQUIRE(test::run_cli("bake -q --task 0 " + q(dir + "/farm"), &out) == 0);
  volskin::write_file_atomic(dir + "/elbow.gltf", volskin::read_file(dir + "/elbow.gltf") + " ");  // same JSON, new bytes
  CHECK(test::run_cli("bake -q --task 1 " + q(dir + "/farm"), &out) == 2);
  CHECK_MESSAGE(out.find("has changed since the plan") != std::string::npos, out);
  CHECK(out.find("line 3") != std::string::npos);
  CHECK(test::run_cli("merge " + q(dir + "/farm"), &out) == 2);
  CHECK(out.find("has changed since the plan") != std::string::npos);
  // A manifest without the input's size and hash is not a plan of this volskin.
  check_refused(dir + "/farm", 1, [](json& l) { l.erase("input_hash"); }, "line 2: 'input_hash' is missing");
}

TEST_CASE("farm files: a task's last frame past the clip or past --max-frames is exit 2 naming the line (F17)") {
  const std::string farm = test::scratch_dir("farm_last");
  plan(elbow(), farm, 30, "--fps 24");
  const std::vector<json> good = manifest_lines(farm);
  check_refused(farm, 1, [](json& l) { l["last"] = 2000000000; }, "line 2: 'last' is past frame 1e9");
  write_manifest(farm, good);
  write_manifest(farm, good);
  check_refused(farm, 1, [](json& l) { l["last"] = 40000; }, "line 2: 'last' 40000 is past --max-frames (30000)");
  write_manifest(farm, good);
  std::vector<json> lines = manifest_lines(farm);
  lines[1]["last"] = 100;  // the clip has 25 frames at 24 fps; the task clamped it before
  write_manifest(farm, lines);
  std::string out;
  CHECK(test::run_cli("bake -q --task 0 " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find("line 2: frame 100 is past the end of 'bend'") != std::string::npos, out);
  CHECK_FALSE(fs::exists(farm + "/elbow/chunks/0000-0100"));
}

namespace {

// A farm of elbow in `format`, its tasks run: the first chunk's folder.
std::string baked_farm(const std::string& farm, const std::string& format) {
  run_tasks(farm, plan(elbow(), farm, 10, "--fps 24 --format " + format));
  return farm + "/elbow/chunks/0000-0009";
}

void write_doubles(const std::string& path, double value) {
  std::string bytes = volskin::read_file(path);
  for (size_t i = 0; i + 8 <= bytes.size(); i += 8) std::memcpy(&bytes[i], &value, 8);
  volskin::write_file_atomic(path, bytes);
}

// merge refuses naming `file`, and moves nothing: chunks/ stays, no frame in the bake folder.
void check_merge_refuses(const std::string& farm, const std::string& file) {
  std::string out;
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find(file) != std::string::npos, out);
  CHECK(fs::exists(farm + "/elbow/chunks/0000-0009/volume.csv"));
  for (const auto& e : fs::directory_iterator(farm + "/elbow"))
    CHECK_MESSAGE(e.path().filename().string().rfind("frame_", 0) != 0, e.path());
  CHECK_FALSE(fs::exists(farm + "/elbow/volume.csv"));
  CHECK_FALSE(fs::exists(farm + "/elbow/elbow.glb"));
}

}  // namespace

TEST_CASE("farm files: rig deltas holding NaN, inf or 1e39 are exit 2 naming the file, nothing moved (F18)") {
  for (const double bad : {std::nan(""), double(INFINITY), 1e39}) {
    CAPTURE(bad);
    const std::string farm = test::scratch_dir("farm_rig_nan");
    const std::string chunk = baked_farm(farm, "rig");
    write_doubles(chunk + "/frame_0004.rigdelta", bad);
    check_merge_refuses(farm, "frame_0004.rigdelta");
  }
}

TEST_CASE("farm files: a truncated, empty, random or NaN OBJ/glb frame is exit 2 naming it, nothing moved (F19)") {
  const std::map<std::string, std::function<std::string(const std::string&)>> damage = {
      {"truncated", [](const std::string& b) { return b.substr(0, b.size() / 2); }},
      {"empty", [](const std::string&) { return std::string(); }},
      {"random", [](const std::string& b) { return std::string(b.size(), '\x5a'); }},
      {"nan", [](const std::string& b) {
         std::string s = b;
         const size_t v = s.find("\nv ");
         return s.replace(v + 3, s.find(' ', v + 3) - v - 3, "nan");
       }}};
  for (const char* format : {"obj", "glb"})
    for (const auto& [name, change] : damage) {
      if (name == "nan" && std::string(format) == "glb") continue;  // a glb's floats: the random case
      CAPTURE(format);
      CAPTURE(name);
      const std::string farm = test::scratch_dir("farm_bad_frame");
      const std::string file = baked_farm(farm, format) + "/frame_0003." + format;
      volskin::write_file_atomic(file, change(volskin::read_file(file)));
      check_merge_refuses(farm, "frame_0003." + std::string(format));
    }
}

TEST_CASE("farm files: a bad .vatframe is exit 2 naming it, before any frame is moved (F25)") {
  for (const bool nan : {false, true}) {
    CAPTURE(nan);
    const std::string farm = test::scratch_dir("farm_bad_vat");
    const std::string file = baked_farm(farm, "vat") + "/frame_0002.vatframe";
    if (nan) write_doubles(file, std::nan(""));
    else volskin::write_file_atomic(file, volskin::read_file(file).substr(8));
    check_merge_refuses(farm, "frame_0002.vatframe");
  }
}

TEST_CASE("farm files: a chunk of another format, or a stray frame in the bake folder, is exit 2 naming it") {
  const std::string farm = test::scratch_dir("farm_mixed"), other = test::scratch_dir("farm_mixed_glb");
  const std::string chunk = baked_farm(farm, "obj"), glb = baked_farm(other, "glb");
  fs::remove(chunk + "/frame_0005.obj");
  fs::copy(glb + "/frame_0005.glb", chunk + "/frame_0005.glb");
  check_merge_refuses(farm, "frame_0005.glb");
  fs::remove(chunk + "/frame_0005.glb");
  REQUIRE(test::run_cli("bake -q --task 0 " + q(farm)) == 0);  // the chunk baked again
  volskin::write_file_atomic(farm + "/elbow/frame_0099.obj", "not of this bake");
  std::string out;
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK_MESSAGE(out.find("frame_0099.obj") != std::string::npos, out);
  fs::remove(farm + "/elbow/frame_0099.obj");
  CHECK(test::run_cli("merge " + q(farm), &out) == 0);
}

TEST_CASE("farm files: a merge cut short (frames half moved, temporaries left) is finished by the next (F20)") {
  for (const char* format : {"obj", "vat"}) {
    CAPTURE(format);
    const std::string farm = test::scratch_dir("farm_resume"), one = test::scratch_dir("farm_resume_one");
    const std::string chunk = baked_farm(farm, format);
    const std::string ext = std::string(format) == "obj" ? ".obj" : ".vatframe";
    // As a merge killed after its marker and three frames of the first chunk.
    volskin::write_file_atomic(farm + "/elbow/.volskin-merging", "");
    for (const char* k : {"0000", "0001", "0002"})
      fs::rename(chunk + "/frame_" + std::string(k) + ext, farm + "/elbow/frame_" + std::string(k) + ext);
    volskin::write_file_atomic(farm + "/elbow/.positions.exr.tmp4242", "half a texture");
    std::string out;
    CHECK_MESSAGE(test::run_cli("merge " + q(farm), &out) == 0, out);
    REQUIRE(test::run_cli("bake -q " + elbow() + " --fps 24 --format " + format + " -o " + q(one), &out) == 0);
    CHECK(test::run_cli("diff " + q(farm + "/elbow") + " " + q(one) + " --tolerance-position 0 --tolerance-volume 0", &out) == 0);
    for (const auto& e : fs::directory_iterator(farm + "/elbow")) {
      const std::string name = e.path().filename().string();
      CHECK_MESSAGE((name[0] != '.' || name == ".volskin-bake.json"), name);
      CHECK(name != "chunks");
    }
  }
}
