// The rig output, replayed with volskin's own loader at and between frames.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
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

TEST_CASE("rig: replaying the corrected elbow gives skinned + displacement at every t_k, sparse and dense") {
  const auto in = load(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("rig_elbow");
  const auto rig = make_rig(*in, 0, 8, Pick::NearJoints);  // t_k = k/8: exact float32 keys
  REQUIRE(rig->times.size() == 9);
  // 7 rings of 25 vertices have two influences; frame 1 moves nothing.
  CHECK(rig->writer->nonzero_deltas() == 8 * 175);
  const std::string sparse = rig->writer->finish();
  const std::string dense = rig->writer->finish(MorphStorage::Dense);
  const std::string smallest = rig->writer->finish(MorphStorage::Smallest);
  CHECK(sparse.size() < dense.size());
  CHECK(smallest.size() <= sparse.size());
  const std::string sparse_path = write_scratch(dir, "elbow_rig.glb", sparse);
  const std::string dense_path = write_scratch(dir, "elbow_rig_dense.glb", dense);
  const std::string smallest_path = write_scratch(dir, "elbow_rig_smallest.glb", smallest);
  check_replay(*in, *rig, sparse_path);
  check_replay(*in, *rig, dense_path);
  check_replay(*in, *rig, smallest_path);
  check_midpoints(*in, *rig, sparse_path);

  // The rest of the file is the input's: the skin, the clip's rotation
  // channel, now with the new weights channel.
  const tinygltf::Model m = parse_glb(sparse);
  CHECK(m.skins.size() == 1);
  CHECK(m.meshes.size() == 1);
  CHECK(m.buffers.size() == 1);
  REQUIRE(m.animations.size() == 1);
  REQUIRE(m.animations[0].channels.size() == 2);
  CHECK(m.animations[0].channels[1].target_path == "weights");
  CHECK(m.animations[0].samplers[1].interpolation == "LINEAR");
  const auto& prim = m.meshes[0].primitives[0];
  REQUIRE(prim.targets.size() == 8);  // 9 frames, frame 1 moves nothing: no target
  const tinygltf::Accessor& t0 = m.accessors[size_t(prim.targets[0].at("POSITION"))];
  const tinygltf::Accessor& t1 = m.accessors[size_t(prim.targets[1].at("POSITION"))];
  CHECK(t0.sparse.isSparse);
  CHECK(t0.bufferView == -1);
  CHECK(t0.sparse.count == 175);
  CHECK(t1.sparse.count == 175);  // frame 2's
  CHECK(t0.minValues.size() == 3);

  // Different frames set from several threads give the same file.
  RigWriter threaded(in->ch, 0, rig->times);
  std::vector<std::thread> workers;
  for (size_t w = 0; w < 3; ++w)
    workers.emplace_back([&, w] {
      for (size_t k = w; k < rig->times.size(); k += 3) threaded.set_frame(k, rig->deltas[k].data());
    });
  for (auto& t : workers) t.join();
  CHECK(threaded.finish() == sparse);

  // Sizes for the report: the bake moves only the vertices near the joint.
  const auto rig30 = make_rig(*in, 0, 30, Pick::NearJoints);
  std::cout << "elbow rig, " << rig30->times.size() << " frames, " << rig30->writer->nonzero_deltas()
            << " non-zero deltas: sparse " << rig30->writer->finish().size() << " bytes, dense "
            << rig30->writer->finish(MorphStorage::Dense).size() << " bytes (input "
            << fs::file_size(test::testdata("elbow.gltf")) + fs::file_size(test::testdata("elbow.bin"))
            << " bytes)\n";
}

TEST_CASE("rig: existing morph targets and their weights channel keep working (morph.gltf)") {
  const std::string dir = test::scratch_dir("rig_morph");
  SUBCASE("LINEAR weights channel, merged exactly") {
    const auto in = load(test::testdata("features/morph.gltf"));
    const auto rig = make_rig(*in, 0, 10, Pick::EveryThird);
    const std::string path = write_scratch(dir, "morph_rig.glb", rig->writer->finish());
    check_replay(*in, *rig, path);
    check_midpoints(*in, *rig, path);
    // Old targets first, untouched; mesh.weights defaults widened with zeros.
    const tinygltf::Model m = parse_glb(read_file(path));
    REQUIRE(m.meshes[0].weights.size() == 2 + 10);  // 11 frames, frame 1 without correction
    CHECK(m.meshes[0].weights[0] == 0.5);
    CHECK(m.meshes[0].weights[2] == 0);
    CHECK(m.meshes[0].primitives[0].targets[0].at("POSITION") == in->model.meshes[0].primitives[0].targets[0].at("POSITION"));
    size_t weights_channels = 0;
    for (const auto& c : m.animations[0].channels) weights_channels += c.target_path == "weights";
    CHECK(weights_channels == 1);
  }
  SUBCASE("STEP weights channel, and a second animation widened with zeros") {
    auto in = load(test::testdata("features/morph.gltf"));
    in->model.animations[0].samplers[0].interpolation = "STEP";
    in->model.animations.push_back(in->model.animations[0]);
    in->model.animations.back().name = "second";
    reload(*in);
    const auto rig = make_rig(*in, 0, 10, Pick::EveryThird);
    const std::string path = write_scratch(dir, "morph_step_rig.glb", rig->writer->finish());
    check_replay(*in, *rig, path);
    const Character rigged = load_character(path);
    // The step is kept (up to one float32 ulp before the key): just before
    // t = 1 the old targets still have the weights of t = 0.
    const double before = double(std::nextafter(1.0f, 0.0f)) - 1e-7;
    Pose pose = make_pose(in->ch), rpose = make_pose(rigged);
    skin_at(rigged, 0, before, rpose);
    CHECK(rpose.morph_weights[0] == 0);
    CHECK(rpose.morph_weights[1] == 0);
    // The other animation plays uncorrected: new targets at weight 0.
    for (double t : {0.0, 0.3, 0.75, 1.0}) {
      CAPTURE(t);
      CHECK(max_diff(skin_at(rigged, 1, t, rpose), skin_at(in->ch, 1, t, pose)) <= 1e-6 * size_of(in->ch));
      for (size_t w = 2; w < rpose.morph_weights.size(); ++w) CHECK(rpose.morph_weights[w] == 0);
    }
  }
  SUBCASE("CUBICSPLINE weights channel: exact at the frame times") {
    auto in = load(test::testdata("features/morph.gltf"));
    // Keys t = 0, 1; per key in-tangent, value, out-tangent of 2 weights.
    const float cubic[12] = {0, 0, 0, 0, 2, -1, 0.5f, 1, 1, 0.5f, 0, 0};
    auto& buffer = in->model.buffers[0].data;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = (buffer.size() + 3) / 4 * 4;
    view.byteLength = sizeof cubic;
    buffer.resize(view.byteOffset);
    buffer.insert(buffer.end(), reinterpret_cast<const unsigned char*>(cubic),
                  reinterpret_cast<const unsigned char*>(cubic) + sizeof cubic);
    in->model.buffers[0].uri.clear();
    in->model.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = int(in->model.bufferViews.size()) - 1;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = 12;
    in->model.accessors.push_back(a);
    in->model.animations[0].samplers[0].interpolation = "CUBICSPLINE";
    in->model.animations[0].samplers[0].output = int(in->model.accessors.size()) - 1;
    reload(*in);
    const auto rig = make_rig(*in, 0, 10, Pick::EveryThird);
    const std::string path = write_scratch(dir, "morph_cubic_rig.glb", rig->writer->finish());
    check_replay(*in, *rig, path);
  }
}

TEST_CASE("rig: existing sparse target with default weight and no weights channel (sparse.gltf)") {
  const auto in = load(test::testdata("features/sparse.gltf"));
  const std::string dir = test::scratch_dir("rig_sparse");
  const auto rig = make_rig(*in, 0, 10, Pick::EveryThird);
  const std::string path = write_scratch(dir, "sparse_rig.glb", rig->writer->finish());
  check_replay(*in, *rig, path);
  check_midpoints(*in, *rig, path);
}

TEST_CASE("rig: a mesh shared by two skinned nodes gets a copy per node (two_skins.gltf)") {
  const auto in = load(test::testdata("features/two_skins.gltf"));
  const std::string dir = test::scratch_dir("rig_two_skins");
  const auto rig = make_rig(*in, 0, 10, Pick::EveryThird);
  const std::string path = write_scratch(dir, "two_skins_rig.glb", rig->writer->finish());
  check_replay(*in, *rig, path);
  check_midpoints(*in, *rig, path);
  const tinygltf::Model m = parse_glb(read_file(path));
  REQUIRE(m.meshes.size() == 3);
  CHECK(m.nodes[0].mesh == 0);
  CHECK(m.nodes[1].mesh == 1);
  CHECK(m.nodes[2].mesh == 2);
  CHECK(m.meshes[2].name == m.meshes[0].name);
  // cube_A and cube_B got different corrections (vertex index k mod 3 picks
  // differ by node offset), yet share the base attributes.
  CHECK(m.meshes[2].primitives[0].attributes == m.meshes[0].primitives[0].attributes);
  CHECK(m.meshes[2].primitives[0].targets[0] != m.meshes[0].primitives[0].targets[0]);
}

TEST_CASE("rig: a file without animation stores the single correction as the default weights") {
  const auto in = load(test::testdata("features/bind_only.gltf"));
  const std::string dir = test::scratch_dir("rig_bind_only");
  const auto rig = make_rig(*in, -1, 30, Pick::EveryThird);
  const std::string path = write_scratch(dir, "bind_only_rig.glb", rig->writer->finish());
  check_replay(*in, *rig, path);
  const tinygltf::Model m = parse_glb(read_file(path));
  CHECK(m.animations.empty());
  CHECK(m.nodes[0].weights == std::vector<double>{1.0});
}

TEST_CASE("rig: CesiumMan and Fox replay, with the texture embedded") {
  if (!test::shared_assets_available("rigs of CesiumMan and Fox")) return;
  const std::string dir = test::scratch_dir("rig_assets");
  struct Case {
    std::string path;
    int clip;
  };
  for (const Case& c : {Case{test::asset("CesiumMan/glTF/CesiumMan.gltf"), 0},
                        Case{test::asset("Fox/glTF-Binary/Fox.glb"), 1}}) {
    CAPTURE(c.path);
    const auto in = load(c.path);
    const auto rig = make_rig(*in, c.clip, 30, Pick::NearJoints);
    CHECK(rig->writer->warnings().empty());
    const std::string sparse = rig->writer->finish();
    const std::string path = write_scratch(dir, fs::path(c.path).stem().string() + "_rig.glb", sparse);
    check_replay(*in, *rig, path);
    const std::string smallest = rig->writer->finish(MorphStorage::Smallest);
    check_replay(*in, *rig, write_scratch(dir, fs::path(c.path).stem().string() + "_rig_smallest.glb", smallest));
    const tinygltf::Model m = parse_glb(sparse);
    REQUIRE(m.images.size() == 1);
    CHECK(m.images[0].uri.empty());
    CHECK(m.images[0].bufferView >= 0);
    CHECK(m.animations.size() == in->model.animations.size());
    std::cout << fs::path(c.path).filename().string() << " rig, clip " << c.clip << ", " << rig->times.size()
              << " frames, " << rig->writer->nonzero_deltas() << " non-zero deltas: sparse " << sparse.size()
              << " bytes, dense " << rig->writer->finish(MorphStorage::Dense).size() << " bytes, smallest "
              << smallest.size() << " bytes (input "
              << fs::file_size(c.path) << " bytes)\n";
  }
}

TEST_CASE("rig: an image that cannot be read keeps its uri, with a warning") {
  if (!test::shared_assets_available("rig with a missing texture")) return;
  auto in = load(test::asset("CesiumMan/glTF/CesiumMan.gltf"));
  in->model.images[0].uri = "no_such_image.jpg";
  const RigWriter writer(in->ch, 0, {0.5});
  REQUIRE(writer.warnings().size() == 1);
  CHECK(writer.warnings()[0].find("no_such_image.jpg") != std::string::npos);
  const tinygltf::Model m = parse_glb(writer.finish());
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].uri == "no_such_image.jpg");
  CHECK(m.images[0].bufferView == -1);
}

TEST_CASE("rig: frame times that collide in float32 are refused") {
  const auto in = load(test::testdata("elbow.gltf"));
  CHECK_THROWS_AS(RigWriter(in->ch, 0, {0.5, 0.5 + 1e-12}), InputError);
}

