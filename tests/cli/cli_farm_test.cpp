// The farm from the command line: plan, every task, merge, and the result the
// same bytes as a one-machine bake; merge's refusals, --skip-existing, a
// retried task, bad manifests, the exit code worth retrying, frame lists.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

#include "core/file_util.h"
#include "farm_cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }
std::string elbow() { return q(test::testdata("elbow.gltf")); }
std::string arm() { return q(test::testdata("arm.glb")); }

// Every file under `dir` by relative path, with its bytes; the folders'
// records of what volskin wrote (.volskin-bake.json) left out: a frame list's
// lists its frames, the whole bake's all of them.
std::map<std::string, std::string> tree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != ".volskin-bake.json") files[fs::relative(e.path(), dir).string()] = volskin::read_file(e.path().string());
  return files;
}

size_t plan(const std::string& inputs, const std::string& farm, size_t chunk, const std::string& extra = "") {
  return test::plan_farm(inputs, farm, chunk, extra);
}

void run_tasks(const std::string& farm, size_t tasks) { test::run_farm_tasks(farm, tasks); }

}  // namespace

TEST_CASE("farm CLI: the plan's manifest lists tasks that cover every frame once") {
  const std::string farm = test::scratch_dir("farm_plan");
  const size_t tasks = plan(elbow() + " " + arm(), farm, 7, "--fps 24 --correction axis --strict");
  const std::string text = volskin::read_file(farm + "/plan.jsonl");
  std::vector<nlohmann::json> lines;
  for (size_t from = 0; from < text.size(); from = text.find('\n', from) + 1)
    lines.push_back(nlohmann::json::parse(text.substr(from, text.find('\n', from) - from)));
  REQUIRE(lines.size() == tasks + 1);
  CHECK(lines[0]["volskin_plan"] == 1);
  CHECK(lines[0]["tasks"] == tasks);
  CHECK(lines[0]["bake_args"] == nlohmann::json::array({"--fps=24", "--correction=axis", "--strict=true"}));
  std::map<std::string, std::vector<size_t>> frames;  // folder -> frames planned
  for (size_t i = 1; i < lines.size(); ++i) {
    const nlohmann::json& t = lines[i];
    CHECK(t["task"] == i - 1);
    CHECK(fs::path(t["input"].get<std::string>()).is_absolute());
    const size_t first = t["first"], last = t["last"];
    CHECK(last - first + 1 <= 7);
    for (size_t k = first; k <= last; ++k) frames[t["folder"]].push_back(k);
  }
  REQUIRE(frames.size() == 2);  // elbow/ and arm/
  for (const auto& [folder, ks] : frames)
    for (size_t i = 0; i < ks.size(); ++i) CHECK(ks[i] == i);  // 0..K, each once, in order
  CHECK(frames["elbow"].size() == 25);  // elbow's 1 s clip at 24 fps
  std::string out;
  const std::string listed = test::scratch_dir("farm_plan_list");
  REQUIRE(plan(elbow(), listed, 4, "--fps 24 --frames 1-3,10-20") == 4);
  const std::string list_text = volskin::read_file(listed + "/plan.jsonl");
  for (const char* range : {"\"first\":1,", "\"last\":3,", "\"first\":10,", "\"last\":13,", "\"first\":18,", "\"last\":20,"})
    CHECK_MESSAGE(list_text.find(range) != std::string::npos, range);
  CHECK(test::run_cli("plan " + elbow() + " -o " + q(listed + "_past") + " --chunk 4 --frames 1-3,99", &out) == 2);
  CHECK(out.find("frame 99 is past the end of 'bend'") != std::string::npos);
  CHECK(test::run_cli("plan " + elbow() + " -o " + q(farm) + " --chunk 7", &out) == 2);  // a plan is there
  CHECK(out.find("a plan is there already") != std::string::npos);
}

TEST_CASE("farm CLI: plan + every task + merge is the one-machine bake, byte for byte (obj, glb, rig)") {
  for (const char* format : {"obj", "glb", "rig"}) {
    CAPTURE(format);
    const std::string farm = test::scratch_dir(std::string("farm_whole_") + format);
    const std::string one = test::scratch_dir(std::string("farm_one_") + format);
    const std::string opts = std::string("--fps 24 --format ") + format;
    run_tasks(farm, plan(elbow() + " " + arm(), farm, 6, opts));
    std::string out;
    REQUIRE(test::run_cli("merge " + q(farm), &out) == 0);
    CHECK(out.find("merged") != std::string::npos);
    REQUIRE(test::run_cli("bake -q " + elbow() + " " + arm() + " -o " + q(one) + " " + opts, &out) == 0);
    for (const char* input : {"elbow", "arm"}) {
      CAPTURE(input);
      const auto merged = tree(farm + "/" + input), whole = tree(one + "/" + input);
      CHECK(merged.size() == whole.size());
      CHECK(merged == whole);
      CHECK(test::run_cli("diff " + q(farm + "/" + input) + " " + q(one + "/" + input) +
                              " --tolerance-position 0 --tolerance-volume 0", &out) == 0);
    }
    CHECK(test::run_cli("merge " + q(farm), &out) == 0);  // merged before: left as it is
    CHECK(out.find("nothing to merge") != std::string::npos);
  }
}

namespace {

// plan + every task + merge of `inputs` (folders `names`) with `opts` against
// a one-machine bake: every file the same bytes, and diff finds no difference.
void check_farm_is_one_bake(const std::string& inputs, const std::vector<std::string>& names, const std::string& opts,
                            const std::string& tag, size_t chunk) {
  CAPTURE(opts);
  const std::string farm = test::scratch_dir("farm_vat_" + tag), one = test::scratch_dir("farm_vat_one_" + tag);
  run_tasks(farm, plan(inputs, farm, chunk, opts));
  std::string out;
  REQUIRE(test::run_cli("merge " + q(farm), &out) == 0);
  REQUIRE(test::run_cli("bake -q " + inputs + " -o " + q(one) + " " + opts, &out) == 0);
  for (const std::string& name : names) {
    CAPTURE(name);
    const std::string whole_dir = names.size() > 1 ? one + "/" + name : one;  // one input: no subfolder
    const auto merged = tree(farm + "/" + name), whole = tree(whole_dir);
    CHECK(whole.count("vat.json") == 1);
    CHECK(merged.size() == whole.size());  // no chunks/, .vatframe or vat_errors.bin left
    for (const auto& [file, bytes] : whole) {
      CAPTURE(file);
      REQUIRE(merged.count(file));
      CHECK(merged.at(file) == bytes);
    }
    CHECK(test::run_cli("diff " + q(farm + "/" + name) + " " + q(whole_dir) +
                            " --tolerance-position 0 --tolerance-volume 0", &out) == 0);
  }
  CHECK(test::run_cli("merge " + q(farm), &out) == 0);  // merged before: left as it is
  CHECK(out.find("nothing to merge") != std::string::npos);
}

}  // namespace

TEST_CASE("farm CLI: plan + every task + merge is the one-machine bake, byte for byte (vat)") {
  const std::string inputs = elbow() + " " + arm();
  check_farm_is_one_bake(inputs, {"elbow", "arm"}, "--fps 24 --format vat", "default", 6);
  check_farm_is_one_bake(inputs, {"elbow", "arm"}, "--fps 24 --format vat --vat-precision float --vat-normals none",
                         "float", 7);
  // A chunk without its errors file (not a vat task's) is refused, naming it; nothing is moved.
  const std::string farm = test::scratch_dir("farm_vat_refused");
  run_tasks(farm, plan(elbow(), farm, 10, "--fps 24 --format vat"));
  const fs::path chunk = fs::path(farm) / "elbow" / "chunks" / "0010-0019";
  fs::remove(chunk / "vat_errors.bin");
  std::string out;
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK(out.find("0010-0019/vat_errors.bin: missing") != std::string::npos);
  CHECK(fs::exists(chunk / "frame_0010.vatframe"));
  CHECK(!fs::exists(fs::path(farm) / "elbow" / "vat.json"));
  if (!test::shared_assets_available("farm CLI vat with CesiumMan")) return;
  const std::string cesium = q(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"));
  check_farm_is_one_bake(cesium, {"CesiumMan"}, "--fps 10 --oracle off --format vat", "cesium", 5);
  check_farm_is_one_bake(cesium, {"CesiumMan"}, "--fps 10 --oracle off --format vat --vat-precision float --vat-normals none",
                         "cesium_float", 8);
}

TEST_CASE("farm CLI: merge refuses a missing and a duplicated frame, naming it, and moves nothing") {
  const std::string farm = test::scratch_dir("farm_refusals");
  run_tasks(farm, plan(elbow(), farm, 10, "--fps 24"));
  const fs::path chunks = fs::path(farm) / "elbow" / "chunks";
  fs::rename(chunks / "0010-0019", fs::path(farm) / "kept");
  std::string out;
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK(out.find("frames 10-19 missing") != std::string::npos);
  CHECK(fs::exists(chunks / "0000-0009" / "frame_0000.obj"));
  // Back, and a stale chunk of another chunking that holds frame 12 again.
  fs::rename(fs::path(farm) / "kept", chunks / "0010-0019");
  REQUIRE(test::run_cli("bake -q " + elbow() + " --fps 24 --frames 12:12 -o " + q((chunks / "0012-0012").string()), &out) == 0);
  CHECK(test::run_cli("merge " + q(farm), &out) == 2);
  CHECK(out.find("frame 12: duplicated") != std::string::npos);
  CHECK(out.find("0012-0012/volume.csv") != std::string::npos);
  CHECK(!fs::exists(fs::path(farm) / "elbow" / "volume.csv"));
  fs::remove_all(chunks / "0012-0012");
  CHECK(test::run_cli("merge " + q(farm), &out) == 0);
}

TEST_CASE("farm CLI: --skip-existing skips a finished chunk, a retried task replaces it whole") {
  const std::string farm = test::scratch_dir("farm_retry");
  plan(elbow(), farm, 10, "--fps 24");
  const std::string manifest = q(farm + "/plan.jsonl");
  const fs::path chunk = fs::path(farm) / "elbow" / "chunks" / "0010-0019";
  std::string out;
  REQUIRE(test::run_cli("bake -q --task 1 " + manifest, &out) == 0);
  const auto first = tree(chunk.string());
  CHECK(first.size() == 11);  // 10 frames and volume.csv
  volskin::write_file_atomic((chunk / "stale.txt").string(), "from an earlier try");
  CHECK(test::run_cli("bake --skip-existing --task 1 " + manifest, &out) == 0);
  CHECK(out.find("is done, skipped") != std::string::npos);
  CHECK(fs::exists(chunk / "stale.txt"));
  CHECK(test::run_cli("bake -q --task 1 " + manifest, &out) == 0);  // a retry: the chunk anew
  CHECK(tree(chunk.string()) == first);
  CHECK(test::run_cli("bake -q --skip-existing --task 0 " + manifest, &out) == 0);  // not done: baked
  CHECK(fs::exists(fs::path(farm) / "elbow" / "chunks" / "0000-0009" / "volume.csv"));
  for (const auto& e : fs::directory_iterator(chunk.parent_path()))  // no temporaries left
    CHECK(e.path().filename().string()[0] != '.');
}

TEST_CASE("farm CLI: a bad manifest or task is exit 2 naming the file and line, cannot write is 75") {
  const std::string farm = test::scratch_dir("farm_bad");
  const size_t tasks = plan(elbow(), farm, 10, "--fps 24");
  const std::string manifest = farm + "/plan.jsonl";
  std::string out;
  CHECK(test::run_cli("bake --task " + std::to_string(tasks) + " " + q(manifest), &out) == 2);
  CHECK(out.find(manifest + ": has tasks 0-2: no task 3") != std::string::npos);
  std::string text = volskin::read_file(manifest);
  volskin::write_file_atomic(farm + "/bad.jsonl", text.substr(0, text.rfind('\n', text.size() - 2) + 1) + "{oops\n");
  CHECK(test::run_cli("bake --task 0 " + q(farm + "/bad.jsonl"), &out) == 2);
  CHECK(out.find("bad.jsonl: line 4: not a JSON object") != std::string::npos);
  text.replace(text.find("--fps=24"), 8, "--fps=x");
  volskin::write_file_atomic(farm + "/badargs.jsonl", text);
  CHECK(test::run_cli("bake --task 0 " + q(farm + "/badargs.jsonl"), &out) == 2);
  CHECK(out.find("badargs.jsonl: line 1: bake_args") != std::string::npos);
  // The chunks' folder cannot be made (a file is in the way): worth retrying.
  fs::create_directories(fs::path(farm) / "elbow");
  volskin::write_file_atomic(farm + "/elbow/chunks", "in the way");
  CHECK(test::run_cli("bake --task 0 " + q(manifest), &out) == 75);
  CHECK(out.find("worth retrying") != std::string::npos);
  CHECK(test::run_cli("plan " + elbow() + " -o " + q(test::scratch_dir("farm_bad_vat")) + " --chunk 5 --format vat --frames 1-3", &out) == 2);
  CHECK(out.find("a vertex animation texture holds the whole clip") != std::string::npos);
  CHECK(test::run_cli("plan " + elbow() + " -o " + q(test::scratch_dir("farm_bad_rig")) + " --chunk 5 --format rig --frames 1,3", &out) == 2);
  CHECK(out.find("a rig holds the frames of one range") != std::string::npos);
  CHECK(test::run_cli("plan " + elbow() + " -o " + q(test::scratch_dir("farm_bad_zero")) + " --chunk 0", &out) == 2);
  CHECK(test::run_cli("bake " + elbow() + " -o " + q(test::scratch_dir("farm_bad_x")) + " --skip-existing", &out) == 2);
}

TEST_CASE("farm CLI: --frames takes a farm list, its frames are the whole bake's") {
  const std::string list = test::scratch_dir("farm_list"), one = test::scratch_dir("farm_list_whole");
  std::string out;
  REQUIRE(test::run_cli("bake -q " + elbow() + " --fps 24 -o " + q(one), &out) == 0);
  REQUIRE(test::run_cli("bake " + elbow() + " --fps 24 --frames 1-3,5,7-20:4 -o " + q(list), &out) == 0);
  CHECK(out.find("baked 8 frames") != std::string::npos);
  const auto files = tree(list), whole = tree(one);
  CHECK(files.size() == 9);
  for (const auto& [name, bytes] : files)
    if (name != "volume.csv") CHECK_MESSAGE(bytes == whole.at(name), name);
  // Rows as the whole bake's but for exact_method, which marks the list's own first, last and worst.
  const std::string report = files.at("volume.csv"), whole_report = whole.at("volume.csv");
  size_t rows = 0;
  for (size_t at = report.find('\n') + 1; at < report.size(); at = report.find('\n', at) + 1, ++rows) {
    const std::string line = report.substr(at, report.find('\n', at) - at);
    const std::string frame = line.substr(0, line.find(','));
    const size_t in_whole = whole_report.find("\n" + frame + ",") + 1;
    REQUIRE(in_whole > 0);
    const std::string whole_line = whole_report.substr(in_whole, whole_report.find('\n', in_whole) - in_whole);
    CHECK(line.substr(0, line.rfind(',')) == whole_line.substr(0, whole_line.rfind(',')));
    const bool checked = frame == "1" || frame == "19";  // the list's first and last (and worst)
    if (checked) CHECK(line.substr(line.rfind(',')) == ",fast+cgal");
  }
  CHECK(rows == 8);
  CHECK(test::run_cli("diff " + q(list) + " " + q(one) + " --tolerance-position 0 --tolerance-volume 0", &out) == 1);
  CHECK(out.find("8 frames compared") != std::string::npos);  // the 8 are the same; B has more
  CHECK(out.find("max distance 0 (allowed 0), rms 0, volume difference 0, drift difference 0") != std::string::npos);
  REQUIRE(test::run_cli("bake -q " + elbow() + " --fps 24 --frames 2-6 -o " + q(test::scratch_dir("farm_list_range")), &out) == 0);
  CHECK(tree(test::scratch_path("farm_list_range")).size() == 6);  // one run: a range, no chunks left
  CHECK(test::run_cli("bake -q " + elbow() + " --fps 24 --frames 1,3 --format vat -o " + q(test::scratch_dir("farm_list_vat")), &out) == 2);
  CHECK(test::run_cli("bake -q " + elbow() + " --fps 24 --frames 1,30 -o " + q(test::scratch_dir("farm_list_past")), &out) == 2);
  CHECK(out.find("frame 30 is past the end of 'bend'") != std::string::npos);
  CHECK(!fs::exists(test::scratch_path("farm_list_past") + "/chunks"));
}

TEST_CASE("farm CLI: a textured character's OBJ materials and every clip merge as one bake writes them") {
  if (!test::shared_assets_available("farm CLI with CesiumMan and Fox")) return;
  const std::string farm = test::scratch_dir("farm_assets"), one = test::scratch_dir("farm_assets_one");
  const std::string inputs = q(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb")) + " " +
                             q(test::asset("Fox/glTF-Binary/Fox.glb"));
  const std::string opts = "--animation all --frames 0-4 --oracle off --fps 10";
  run_tasks(farm, plan(inputs, farm, 2, opts));
  std::string out;
  REQUIRE(test::run_cli("merge " + q(farm), &out) == 0);
  REQUIRE(test::run_cli("bake -q " + inputs + " -o " + q(one) + " --animation all --frames 0:4 --oracle off --fps 10", &out) == 0);
  const auto merged = tree(farm), whole = tree(one);
  size_t textures = 0, compared = 0;
  for (const auto& [name, bytes] : whole) {
    CAPTURE(name);
    textures += name.find("texture_") != std::string::npos;
    REQUIRE(merged.count(name));
    CHECK(merged.at(name) == bytes);
    ++compared;
  }
  CHECK(textures > 0);  // CesiumMan's base colour image, beside materials.mtl
  CHECK(merged.size() == compared + 1);  // and plan.jsonl

  // A rig of a selection of every clip, dense targets, only the baked clip kept: assembled at the merge.
  const std::string rig = test::scratch_dir("farm_assets_rig"), rig_one = test::scratch_dir("farm_assets_rig_one");
  const std::string rig_opts = "--animation all --oracle off --fps 10 --format rig --rig-targets dense --rig-clips baked";
  run_tasks(rig, plan(inputs, rig, 2, rig_opts + " --frames 2-6"));
  REQUIRE(test::run_cli("merge " + q(rig), &out) == 0);
  REQUIRE(test::run_cli("bake -q " + inputs + " -o " + q(rig_one) + " " + rig_opts + " --frames 2:6", &out) == 0);
  const auto rig_merged = tree(rig), rig_whole = tree(rig_one);
  for (const auto& [name, bytes] : rig_whole) {
    CAPTURE(name);
    REQUIRE(rig_merged.count(name));
    CHECK(rig_merged.at(name) == bytes);
  }
  CHECK(rig_merged.size() == rig_whole.size() + 1);
  size_t rigs = 0;
  for (const auto& [name, bytes] : rig_whole) rigs += name.size() > 4 && name.substr(name.size() - 4) == ".glb";
  CHECK(rigs == 2);  // CesiumMan's clip, and one for the Fox's three
  CHECK(rig_whole.count("Fox/Fox.glb"));
}

TEST_CASE("farm CLI: a task ended by SIGTERM exits 75 and leaves no chunk") {
  if (!test::shared_assets_available("farm CLI SIGTERM")) return;
  const std::string farm = test::scratch_dir("farm_sigterm");
  // Long enough to be running when the signal comes: CGAL on every frame, one thread.
  plan(q(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb")), farm, 1000, "--oracle cgal --fps 300 --threads 1");
  std::string out;
  const int rc = test::run_cli("bake -q --task 0 " + q(farm) + " 2>&1 & pid=$!; " + test::kWaitForSignalHandlers +
                                   "sleep 1; kill -TERM $pid; wait $pid", &out);
  CHECK_MESSAGE(rc == 75, out);
  CHECK(out.find("worth retrying") != std::string::npos);
  const fs::path chunks = fs::path(farm) / "CesiumMan" / "chunks";
  CHECK((!fs::exists(chunks) || fs::is_empty(chunks)));
}
