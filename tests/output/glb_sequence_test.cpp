// glb frame sequences, read back with tinygltf.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/file_util.h"
#include "gltf/accessor.h"
#include "output/glb_sequence.h"
#include "output/gltf_out_support.h"
#include "rig/skinning.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

using namespace gltf_test;
namespace fs = std::filesystem;

TEST_CASE("round_to_float32 gives what a float32 reader gets back") {
  const double in[4] = {0.1, 1.0 / 3, -2.5, 1e-50};
  double out[4];
  round_to_float32(in, 4, out);
  for (int i = 0; i < 4; ++i) CHECK(out[i] == double(float(in[i])));
  CHECK(out[2] == -2.5);
  round_to_float32(in, 4, const_cast<double*>(in));  // in place
  CHECK(in[0] == double(0.1f));
}

TEST_CASE("glb frames read back with tinygltf: positions, normals, UVs, triangles (elbow, creature)") {
  for (const char* name : {"elbow.gltf", "creature.gltf"}) {
    CAPTURE(name);
    const auto in = load(test::testdata(name));
    const Topology topo = build_topology(in->ch);
    const GlbSequenceWriter writer(in->ch);
    CHECK(writer.warnings().empty());
    std::string bytes;
    const Clip& clip = in->ch.clips[0];
    for (size_t k = 0; k < 3; ++k) {
      const double t = clip.start + (clip.end - clip.start) * double(k) / 2;
      const Frame f = make_frame(*in, topo, 0, t, k);
      writer.format(f.positions.data(), f.normals.data(), bytes);  // one buffer, reused
      CHECK(bytes.size() == writer.size());
      check_frame(*in, f, bytes);
    }
    const tinygltf::Model m = parse_glb(bytes);
    CHECK(m.materials.empty());
    CHECK(m.images.empty());
    CHECK(m.buffers.size() == 1);
  }
}

TEST_CASE("glb frames from several threads at once equal the serial ones") {
  const auto in = load(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(in->ch);
  const GlbSequenceWriter writer(in->ch);
  std::vector<Frame> frames;
  std::vector<std::string> serial(8), parallel(8);
  for (size_t k = 0; k < 8; ++k) {
    frames.push_back(make_frame(*in, topo, 0, double(k) / 7, k));
    writer.format(frames[k].positions.data(), frames[k].normals.data(), serial[k]);
  }
  std::vector<std::thread> workers;
  for (size_t w = 0; w < 4; ++w)
    workers.emplace_back([&, w] {
      std::string buffer;
      for (size_t k = w; k < 8; k += 4) {
        writer.format(frames[k].positions.data(), frames[k].normals.data(), buffer);
        parallel[k] = buffer;
      }
    });
  for (auto& t : workers) t.join();
  CHECK(serial == parallel);
  CHECK(serial[2] != serial[3]);
}

TEST_CASE("glb frames: zero and off-unit normals are written as unit vectors") {
  const auto in = load(test::testdata("elbow.gltf"));
  const GlbSequenceWriter writer(in->ch);
  std::vector<double> normals(in->ch.rest_normals.size(), 0.0);  // all zero
  normals[0] = 2;                                                // vertex 0: (2, 0, 0)
  std::string bytes;
  writer.format(in->ch.rest_positions.data(), normals.data(), bytes);
  const tinygltf::Model m = parse_glb(bytes);
  const AccessorData n = read_accessor(m, m.meshes[0].primitives[0].attributes.at("NORMAL"), "frame", "NORMAL");
  CHECK(n.values[0] == 1);
  CHECK(n.values[1] == 0);
  CHECK(n.values[2] == 0);
  CHECK(n.values[3] == 0);
  CHECK(n.values[4] == 0);
  CHECK(n.values[5] == 1);
}

TEST_CASE("glb frames carry the material, texture, sampler and image (CesiumMan, Fox)") {
  if (!test::shared_assets_available("glb frames of CesiumMan and Fox")) return;
  const std::string dir = test::scratch_dir("glb_materials");
  struct Case {
    std::string path;
    int clip;
    std::string image_file;  // the image's bytes as the input has them
    std::string mime;
  };
  const std::string cesium_jpg = test::asset("CesiumMan/glTF/CesiumMan_img0.jpg");
  const std::vector<Case> cases = {
      {test::asset("CesiumMan/glTF/CesiumMan.gltf"), 0, cesium_jpg, "image/jpeg"},     // external file
      {cesium_with_data_uri_image(dir), 0, cesium_jpg, "image/jpeg"},                  // data: URI
      {test::asset("Fox/glTF-Binary/Fox.glb"), 1, test::asset("Fox/glTF/Texture.png"), "image/png"},  // bufferView
  };
  for (const Case& c : cases) {
    CAPTURE(c.path);
    const auto in = load(c.path);
    const Topology topo = build_topology(in->ch);
    const GlbSequenceWriter writer(in->ch);
    CHECK(writer.warnings().empty());
    const Clip& clip = in->ch.clips[size_t(c.clip)];
    const Frame f = make_frame(*in, topo, c.clip, 0.5 * (clip.start + clip.end), 2);
    std::string bytes;
    writer.format(f.positions.data(), f.normals.data(), bytes);
    check_frame(*in, f, bytes);
    const tinygltf::Model m = parse_glb(bytes);
    REQUIRE(m.materials.size() == 1);
    REQUIRE(m.textures.size() == 1);
    REQUIRE(m.images.size() == 1);
    CHECK(m.samplers.size() == 1);
    CHECK(m.materials[0].pbrMetallicRoughness.baseColorTexture.index == 0);
    CHECK(m.materials[0].pbrMetallicRoughness.roughnessFactor ==
          in->model.materials[0].pbrMetallicRoughness.roughnessFactor);
    CHECK(m.textures[0].source == 0);
    CHECK(m.textures[0].sampler == 0);
    CHECK(m.samplers[0].minFilter == in->model.samplers[0].minFilter);
    CHECK(m.images[0].mimeType == c.mime);
    CHECK(m.images[0].uri.empty());
    CHECK(image_bytes(m, 0) == read_file(c.image_file));
    CHECK(m.asset.copyright == in->model.asset.copyright);
  }
}

TEST_CASE("glb frames leave out textures they cannot carry, with a warning") {
  if (!test::shared_assets_available("glb frames with a missing texture")) return;
  auto in = load(test::asset("CesiumMan/glTF/CesiumMan.gltf"));
  std::string expected;
  SUBCASE("an image that cannot be read") {
    in->model.images[0].uri = "no_such_image.jpg";
    expected = "no_such_image.jpg";
  }
  SUBCASE("a texture read through TEXCOORD_1, which the frames do not have") {
    in->model.materials[0].pbrMetallicRoughness.baseColorTexture.texCoord = 1;
    expected = "TEXCOORD_1";
  }
  const GlbSequenceWriter writer(in->ch);
  REQUIRE(writer.warnings().size() == 1);
  CHECK(writer.warnings()[0].find("baseColorTexture") != std::string::npos);
  CHECK(writer.warnings()[0].find(expected) != std::string::npos);
  std::string bytes;
  writer.format(in->ch.rest_positions.data(), in->ch.rest_normals.data(), bytes);
  const tinygltf::Model m = parse_glb(bytes);
  REQUIRE(m.materials.size() == 1);
  CHECK(m.materials[0].name == in->model.materials[0].name);
  CHECK(m.materials[0].pbrMetallicRoughness.baseColorTexture.index == -1);
  CHECK(m.textures.empty());
  CHECK(m.images.empty());
}

