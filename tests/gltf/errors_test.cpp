// Every kind of bad input is an InputError naming the file, the glTF field and
// the problem, and the CLI exits 2 on it.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "core/file_util.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {
struct Bad {
  const char* file;
  const char* field;    // must appear in the message
  const char* problem;  // must appear in the message
};
const Bad kBad[] = {
    {"syntax.gltf", "", "JSON"},
    {"missing_bin.gltf", "buffers[0].uri", "not found"},
    {"short_bin.gltf", "buffers[0]", "byteLength"},
    {"accessor_range.gltf", "accessors[0]", "buffer view has 96 bytes"},
    {"view_range.gltf", "bufferViews[7]", "exceeds buffers[0]"},
    {"count_mismatch.gltf", "meshes[0].primitives[0].attributes.JOINTS_0", "POSITION has 8"},
    {"index_range.gltf", "meshes[0].primitives[0].indices", "out of range"},
    {"joint_range.gltf", "meshes[0].primitives[0].attributes.JOINTS_0", "skin has 1 joints"},
    {"nan_position.gltf", "accessors[0]", "NaN"},
    {"inf_weight.gltf", "accessors[3]", "infinite"},
    {"nan_ibm.gltf", "accessors[5]", "NaN"},
    {"singular_ibm.gltf", "skins[0].inverseBindMatrices", "not invertible"},
    {"no_joints.gltf", "skins[0].joints", "no joints"},
    {"times_order.gltf", "animations[0].samplers[0].input", "strictly increase"},
    {"output_length.gltf", "animations[0].samplers[0].output", "3 keys need 3"},
    {"cycle.gltf", "nodes[", "cycle"},
    {"draco.gltf", "extensionsRequired[0]", "KHR_draco_mesh_compression"},
    {"lines.gltf", "meshes[0].primitives[0].mode", "LINES"},
    {"no_skin.gltf", "nodes", "skin"},
    {"no_weights.gltf", "meshes[0].primitives[0].attributes", "WEIGHTS_0"},
    {"huge_count.gltf", "accessors[0]", "2147483648"},
    {"truncated.glb", "GLB", "truncated"},
};
}  // namespace

TEST_CASE("each malformed file is refused with file, field and problem in the message") {
  for (const Bad& b : kBad) {
    const std::string name = b.file;
    CAPTURE(name);
    const std::string path = test::testdata(std::string("bad/") + b.file);
    std::string message;
    try {
      load_character(path);
    } catch (const InputError& e) {
      message = e.what();
    }
    REQUIRE_MESSAGE(!message.empty(), "no InputError for " << b.file);
    CHECK(message.find(path) == 0);
    CHECK(message.find(b.field) != std::string::npos);
    CAPTURE(message);
    CHECK(message.find(b.problem) != std::string::npos);
  }
}

TEST_CASE("the CLI exits 2 on every malformed file and never leaves output behind") {
  for (const Bad& b : kBad) {
    const std::string name = b.file;
    CAPTURE(name);
    const std::string dir = test::scratch_dir("bad_cli");
    std::filesystem::remove(dir);
    std::string out;
    CHECK(test::run_cli("bake \"" + test::testdata(std::string("bad/") + b.file) + "\" -o \"" + dir + "\"", &out) == 2);
    CHECK(out.find("error") != std::string::npos);
    CHECK(out.find(b.field) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir));
  }
}

TEST_CASE("every truncated prefix of a small .glb is refused cleanly") {
  const std::string full = read_file(test::testdata("twist.glb"));
  const std::string dir = test::scratch_dir("prefix");
  const std::string path = dir + "/prefix.glb";
  // Every length near the structure boundaries (header, chunk headers, the end),
  // and a stride through the rest.
  std::vector<size_t> lengths;
  for (size_t n = 0; n < full.size(); ++n)
    if (n < 64 || n + 64 > full.size() || n % 97 == 0) lengths.push_back(n);
  for (size_t n : lengths) {
    CAPTURE(n);
    std::ofstream(path, std::ios::binary).write(full.data(), long(n));
    CHECK_THROWS_AS(load_character(path), InputError);
  }
}

TEST_CASE("every truncated prefix of an external .bin is refused cleanly") {
  // elbow.gltf with its buffer cut short at every length near the ends and on a
  // stride through the middle: a missing-bytes message naming buffers[0].
  const std::string bin = read_file(test::testdata("elbow.bin"));
  const std::string gltf = read_file(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("bin_prefix");
  std::ofstream(dir + "/elbow.gltf", std::ios::binary) << gltf;
  for (size_t n = 0; n < bin.size(); n += (n < 64 || n + 64 > bin.size()) ? 1 : 211) {
    CAPTURE(n);
    std::ofstream(dir + "/elbow.bin", std::ios::binary).write(bin.data(), long(n));
    std::string message;
    try {
      load_character(dir + "/elbow.gltf");
    } catch (const InputError& e) {
      message = e.what();
    }
    CHECK(message.find("buffers[0]") != std::string::npos);
  }
}

TEST_CASE("an unwritable output folder is a clear error (exit 2) and leaves nothing behind") {
  if (::geteuid() == 0) {
    // root ignores permission bits; a path under a regular file fails for everyone.
    const std::string dir = test::scratch_dir("unwritable");
    std::ofstream(dir + "/file") << "x";
    std::string out;
    CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "/file/out\"", &out) == 2);
    CHECK(out.find(dir + "/file/out") != std::string::npos);
  }
  const std::string dir = test::scratch_dir("readonly");
  std::filesystem::permissions(dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  std::string out;
  const int code = test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force", &out);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  if (::geteuid() == 0) {
    // As root the folder is writable after all: the bake succeeds.
    CHECK(code == 0);
  } else {
    CHECK(code == 2);
    CHECK(out.find("cannot write") != std::string::npos);
    CHECK(std::filesystem::is_empty(dir));
  }
}

TEST_CASE("a bake interrupted by SIGINT exits 130 and leaves only complete frames") {
  const std::string dir = test::scratch_dir("interrupt");
  // A long bake (CesiumMan-free: the elbow at a high rate), interrupted after it starts.
  const std::string cmd = std::string("\"") + VOLSKIN_CLI + "\" bake \"" + test::testdata("elbow.gltf") + "\" -q --force --fps 3000 -o \"" + dir +
                          "\" & pid=$!; sleep 0.5; kill -INT $pid; wait $pid; echo rc=$?";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[256] = {0};
  std::string out;
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  INFO(out);
  if (out.find("rc=0") != std::string::npos) {
    MESSAGE("the bake finished before the signal arrived; nothing to check");
    return;
  }
  CHECK(out.find("rc=130") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/volume.csv"));
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    CAPTURE(name);
    CHECK(name.find(".tmp") == std::string::npos);
    const std::string text = read_file(e.path().string());
    CHECK(text.size() > 1000);
    CHECK(text.back() == '\n');  // complete: the last face line is whole
  }
}

TEST_CASE("every prefix, of every length, of a small skinned .glb is refused cleanly") {
  // A 2 KB skinned glb: the bind-only cube written by the rig output.
  const std::string dir = test::scratch_dir("small_glb");
  REQUIRE(test::run_cli("bake \"" + test::testdata("features/bind_only.gltf") + "\" -q -o \"" + dir +
                        "\" --format rig --correction none") == 0);
  const std::string full = read_file(dir + "/bind_only.glb");
  REQUIRE(full.size() > 1000);
  CHECK(load_character_from_memory(full, "small.glb").vertex_count() == 8);
  size_t refused = 0;
  for (size_t n = 0; n < full.size(); ++n) {
    try {
      load_character_from_memory(full.substr(0, n), "small.glb");
    } catch (const InputError&) {
      ++refused;
    }
  }
  CHECK(refused == full.size());
}

TEST_CASE("a clip spanning an absurd time is refused before anything is allocated") {
  // interp_linear's keys end at t = 4 s; at the highest allowed rate that is
  // fine, but a key at 1e30 s is not.
  Character ch = load_character(test::testdata("features/interp_linear.gltf"));
  ch.clips[0].channels[0].times.back() = 1e30;
  ch.clips[0].end = 1e30;
  BakeOptions opt;
  opt.output_dir = test::scratch_dir("absurd_clip");
  opt.format = OutputFormat::None;
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("more than volskin bakes"), InputError);
}
