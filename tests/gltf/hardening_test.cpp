// The loader's second hardening round (issue 12): every refusal names the field
// in one short line, before tinygltf sees the file; inputs that are not regular
// files are refused before they are read; counts are checked before anything
// is expanded.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

using namespace volskin;
using json = nlohmann::json;

namespace {

// features/interp_linear.gltf: a skinned cube with one translation clip, its
// buffer in a data: URI, so the edits below need no other file.
json base_document() { return json::parse(read_file(test::testdata("features/interp_linear.gltf"))); }

// The message of the InputError that loading `text` (named `name`) throws, or "".
std::string refusal(const std::string& text, const std::string& name = "edited.gltf") {
  try {
    load_character_from_memory(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A message a user can read: starts with the file, one line, a few hundred bytes.
void check_short(const std::string& message, const std::string& file) {
  CAPTURE(message);
  CHECK(message.rfind(file, 0) == 0);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.size() < 400);
  CHECK(message.find("tinygltf") == std::string::npos);
  CHECK(message.find("cannot parse glTF") == std::string::npos);
}

std::string nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

}  // namespace

TEST_CASE("each field tinygltf requires or dereferences is refused by its path, in one short line") {
  struct Edit {
    const char* pointer;   // JSON pointer of the edited value
    json value;            // the new value; null: the member is removed
    const char* expected;  // field path in the message
  };
  const Edit edits[] = {
      {"/accessors/3/count", -4, "accessors[3].count"},
      {"/accessors/3/count", 2.5, "accessors[3].count"},
      {"/accessors/3/count", nullptr, "accessors[3].count"},
      {"/accessors/0/componentType", 5124, "accessors[0].componentType"},
      {"/accessors/0/type", "VEC5", "accessors[0].type"},
      {"/accessors/0/sparse", json{{"count", 1}}, "accessors[0].sparse.indices"},
      {"/bufferViews/0/buffer", nullptr, "bufferViews[0].buffer"},
      {"/bufferViews/0/byteStride", 6, "bufferViews[0].byteStride"},
      {"/bufferViews/0/byteLength", 0, "bufferViews[0].byteLength"},
      {"/buffers/0/byteLength", 0, "buffers[0].byteLength"},
      {"/buffers/0/uri", nullptr, "buffers[0].uri"},
      {"/animations/0/channels/0/sampler", nullptr, "animations[0].channels[0].sampler"},
      {"/animations/0/channels/0/sampler", 3, "animations[0].channels[0].sampler"},
      {"/animations/0/channels/0/target/path", nullptr, "animations[0].channels[0].target.path"},
      {"/animations/0/samplers/0/input", 4294967296.0, "animations[0].samplers[0].input"},
      {"/animations/0/samplers/0/output", nullptr, "animations[0].samplers[0].output"},
      {"/nodes/0/mesh", -1, "nodes[0].mesh"},
      {"/nodes/0/mesh", 4294967296, "nodes[0].mesh"},
      {"/nodes/1/translation", json::array({0, 0}), "nodes[1].translation"},
      {"/nodes/1/rotation", json::array({0, 0, "x", 1}), "nodes[1].rotation[2]"},
      {"/skins/0/joints", nullptr, "skins[0].joints"},
      {"/meshes/0/primitives/0/attributes/POSITION", "0", "meshes[0].primitives[0].attributes.POSITION"},
      {"/meshes/0/primitives/0/indices", 9, "meshes[0].primitives[0].indices"},
      {"/meshes/0/primitives/0/targets", json::array({json{{"POSITION", -2}}}), "meshes[0].primitives[0].targets[0].POSITION"},
      {"/asset", nullptr, "asset"},
      {"/asset/version", 2, "asset.version"},
      {"/scenes", json::object(), "scenes"},
      {"/images", json::array({json::object()}), "images[0]"},
      {"/materials", json::array({json{{"pbrMetallicRoughness", json{{"baseColorFactor", json::array({1, 1})}}}}}),
       "materials[0].pbrMetallicRoughness.baseColorFactor"},
      {"/cameras", json::array({json{{"type", "perspective"}}}), "cameras[0].perspective"},
  };
  for (const Edit& e : edits) {
    json doc = base_document();
    const json::json_pointer at(e.pointer);
    if (e.value.is_null()) doc[at.parent_pointer()].erase(at.back());
    else doc[at] = e.value;
    const std::string message = refusal(doc.dump());
    CAPTURE(e.pointer);
    CAPTURE(message);
    REQUIRE(!message.empty());
    CHECK(message.find(e.expected) != std::string::npos);
    check_short(message, "edited.gltf");
  }
}

TEST_CASE("the indices accessor without a bufferView is named (tinygltf refuses it)") {
  json doc = base_document();
  doc["accessors"][4].erase("bufferView");
  const std::string message = refusal(doc.dump());
  CHECK(message.find("meshes[0].primitives[0].indices") != std::string::npos);
  check_short(message, "edited.gltf");
}

TEST_CASE("JSON nested beyond the depth limit is refused by path before tinygltf recurses into it") {
  // 20,000 levels overflowed tinygltf's stack converting `extras` (SIGSEGV).
  json doc = base_document();
  std::string text = doc.dump();
  text.insert(1, "\"extras\":" + nested(20000) + ",");
  const std::string message = refusal(text);
  CHECK(message.find("extras") != std::string::npos);
  CHECK(message.find("nested deeper than 128") != std::string::npos);
  check_short(message, "edited.gltf");
  // A hundred levels of extras are fine.
  text = doc.dump();
  text.insert(1, "\"extras\":" + nested(100) + ",");
  CHECK(load_character_from_memory(text, "edited.gltf").vertex_count() == 8);
}

TEST_CASE("a number beyond a double is refused by path, not as an internal error") {
  json doc = base_document();
  std::string text = doc.dump();
  const std::string key = "\"translation\":[";
  REQUIRE(text.find("\"name\":\"j\"") != std::string::npos);
  text.replace(text.find("\"name\":\"j\""), 10, "\"name\":\"j\"," + key + "1e309,0,0]");
  const std::string message = refusal(text);
  CHECK(message.find("nodes[1].translation[0]") != std::string::npos);
  CHECK(message.find("1e309") != std::string::npos);
  CHECK(message.find("beyond the range of a double") != std::string::npos);
  check_short(message, "edited.gltf");
}

TEST_CASE("a syntax error gives line and column, never an excerpt of the file") {
  // An unterminated 5,000-character string: nlohmann's text quotes what it last read.
  const std::string text = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"" + std::string(5000, 'y');
  const std::string message = refusal(text);
  CHECK(message.find("JSON") != std::string::npos);
  CHECK(message.find("line 1, column") != std::string::npos);
  CHECK(message.find("yyyyyyyyyy") == std::string::npos);
  check_short(message, "edited.gltf");
}

TEST_CASE("buffer sources: data URIs checked as tinygltf decodes them, uris cut short in messages") {
  json doc = base_document();
  const std::string payload = doc["buffers"][0]["uri"].get<std::string>().substr(37);
  SUBCASE("a data URI without ;base64 (tinygltf would look for a file named after the whole URI)") {
    doc["buffers"][0]["uri"] = "data:application/octet-stream," + payload;
    const std::string message = refusal(doc.dump());
    CHECK(message.find("buffers[0].uri") != std::string::npos);
    CHECK(message.find(payload.substr(0, 100)) == std::string::npos);
    check_short(message, "edited.gltf");
  }
  SUBCASE("a data URI one byte short of byteLength") {
    doc["buffers"][0]["byteLength"] = doc["buffers"][0]["byteLength"].get<int>() + 1;
    const std::string message = refusal(doc.dump());
    CHECK(message.find("buffers[0]") != std::string::npos);
    CHECK(message.find("holds 536 bytes but byteLength is 537") != std::string::npos);
    check_short(message, "edited.gltf");
  }
  SUBCASE("a uri of 5,000 characters") {
    doc["buffers"][0]["uri"] = std::string(5000, 'x') + ".bin";
    const std::string message = refusal(doc.dump());
    CHECK(message.find("buffers[0].uri") != std::string::npos);
    check_short(message, "edited.gltf");
  }
}

TEST_CASE("a GLB buffer of byteLength 0 or beyond its BIN chunk is refused by field") {
  // The rig output of the bind-only cube: a small skinned .glb.
  const std::string dir = test::scratch_dir("glb_bytelength");
  REQUIRE(test::run_cli("bake \"" + test::testdata("features/bind_only.gltf") + "\" -q -o \"" + dir +
                        "\" --format rig --correction none") == 0);
  const std::string glb = read_file(dir + "/bind_only.glb");
  uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  json doc = json::parse(glb.substr(20, json_length));
  for (const uint64_t length : {uint64_t(0), uint64_t(1) << 20}) {
    doc["buffers"][0]["byteLength"] = length;
    std::string text = doc.dump();
    text.resize((text.size() + 3) / 4 * 4, ' ');  // chunks are padded to 4 bytes
    std::string edited = glb.substr(0, 12);
    const uint32_t chunk = uint32_t(text.size()), total = uint32_t(20 + text.size() + glb.size() - 20 - json_length);
    std::memcpy(&edited[8], &total, 4);
    edited += std::string(reinterpret_cast<const char*>(&chunk), 4) + "JSON" + text + glb.substr(20 + json_length);
    const std::string message = refusal(edited, "edited.glb");
    CAPTURE(length);
    CHECK(message.find("buffers[0].byteLength") != std::string::npos);
    check_short(message, "edited.glb");
  }
}

TEST_CASE("a GLB whose header claims more than the file holds is refused before the file is read") {
  // 1 GiB, sparse: reading it would take a gigabyte of memory first.
  const std::string path = test::scratch_dir("big_glb") + "/x.glb";
  {
    std::ofstream f(path, std::ios::binary);
    const uint32_t header[3] = {0x46546C67u, 2, 0xFFFFFFF0u};
    f.write(reinterpret_cast<const char*>(header), sizeof header);
  }
  std::filesystem::resize_file(path, uint64_t(1) << 30);
  CHECK_THROWS_WITH_AS(load_character(path), doctest::Contains("GLB header: truncated GLB: the header declares 4294967280"),
                       InputError);
}

TEST_CASE("inputs that are not regular files are refused before anything is read") {
  const std::string dir = test::scratch_dir("not_regular");
  SUBCASE("a directory") {
    std::filesystem::create_directories(dir + "/x.gltf");
    CHECK_THROWS_WITH_AS(load_character(dir + "/x.gltf"), doctest::Contains("is a directory"), InputError);
  }
  SUBCASE("a FIFO with no writer: refused at once, not read forever") {
    REQUIRE(::mkfifo((dir + "/x.gltf").c_str(), 0600) == 0);
    CHECK_THROWS_WITH_AS(load_character(dir + "/x.gltf"), doctest::Contains("FIFO"), InputError);
  }
  SUBCASE("a device (/dev/zero never ends)") {
    std::filesystem::create_symlink("/dev/zero", dir + "/x.glb");
    CHECK_THROWS_WITH_AS(load_character(dir + "/x.glb"), doctest::Contains("is a device"), InputError);
  }
  SUBCASE("the same as a buffer's uri: named by the field") {
    json doc = base_document();
    doc["buffers"][0]["uri"] = "pipe.bin";
    std::ofstream(dir + "/in.gltf") << doc.dump();
    REQUIRE(::mkfifo((dir + "/pipe.bin").c_str(), 0600) == 0);
    CHECK_THROWS_WITH_AS(load_character(dir + "/in.gltf"), doctest::Contains("buffers[0].uri: 'pipe.bin' is a FIFO"),
                         InputError);
    for (const char* uri : {".", "/"}) {
      doc["buffers"][0]["uri"] = uri;
      std::ofstream(dir + "/in.gltf") << doc.dump();
      CHECK_THROWS_WITH_AS(load_character(dir + "/in.gltf"), doctest::Contains("is a directory"), InputError);
    }
  }
  SUBCASE("an image uri naming a FIFO (tinygltf would read every image file)") {
    json doc = base_document();
    doc["images"] = json::array({json{{"uri", "tex.png"}}});
    std::ofstream(dir + "/in.gltf") << doc.dump();
    REQUIRE(::mkfifo((dir + "/tex.png").c_str(), 0600) == 0);
    CHECK_THROWS_WITH_AS(load_character(dir + "/in.gltf"), doctest::Contains("images[0].uri"), InputError);
  }
}

TEST_CASE("counts are checked from the accessors' metadata before anything is expanded") {
  SUBCASE("POSITION without a bufferView: 2^25 vertices the file does not hold") {
    json doc = base_document();
    for (int a : {0, 1, 2, 3}) {
      doc["accessors"][a].erase("bufferView");
      doc["accessors"][a]["count"] = 1 << 25;
    }
    const std::string message = refusal(doc.dump());
    CHECK(message.find("attributes.POSITION") != std::string::npos);
    CHECK(message.find("holds 0 of its 33554432 positions") != std::string::npos);
  }
  SUBCASE("a sparse NORMAL at the largest count, POSITION holding 8") {
    json doc = base_document();
    doc["accessors"][1].erase("bufferView");
    doc["accessors"][1]["count"] = 44739242;
    doc["accessors"][1]["sparse"] = {{"count", 1},
                                     {"indices", {{"bufferView", 4}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", 1}}}};
    const std::string message = refusal(doc.dump());
    CHECK(message.find("attributes.NORMAL: has 44739242 elements but POSITION has 8") != std::string::npos);
  }
  SUBCASE("key times without a bufferView cannot increase") {
    json doc = base_document();
    doc["accessors"][6].erase("bufferView");
    doc["accessors"][6]["count"] = 1 << 25;
    const std::string message = refusal(doc.dump());
    CHECK(message.find("animations[0].samplers[0].input") != std::string::npos);
    CHECK(message.find("cannot strictly increase") != std::string::npos);
  }
  SUBCASE("an output whose count does not follow from the keys, before it is read") {
    json doc = base_document();
    doc["accessors"][7].erase("bufferView");
    doc["accessors"][7]["count"] = 44739242;
    const std::string message = refusal(doc.dump());
    CHECK(message.find("animations[0].samplers[0].output: has 44739242 elements; 3 keys need 3") != std::string::npos);
  }
  SUBCASE("inverse bind matrices without a bufferView") {
    json doc = base_document();
    doc["accessors"][5].erase("bufferView");
    doc["accessors"][5]["count"] = 1 << 23;
    const std::string message = refusal(doc.dump());
    CHECK(message.find("skins[0].inverseBindMatrices") != std::string::npos);
  }
}

TEST_CASE("InputError keeps the field and the problem to one short line") {
  const InputError e("walk.gltf", "nodes[0]\nname", "a\nb" + std::string(100000, 'z'));
  const std::string what = e.what();
  CHECK(what.rfind("walk.gltf: nodes[0] name: a b", 0) == 0);
  CHECK(what.find('\n') == std::string::npos);
  CHECK(what.size() < InputError::kMaxFieldText + InputError::kMaxProblemText + 20);
  CHECK(what.substr(what.size() - 3) == "...");
}
