// The glTF outputs: per-frame .glb files read back with tinygltf, rigs with
// the correction as morph targets replayed with volskin's own loader, and
// every file written checked with the Khronos glTF-Validator.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "test_support.h"
#include "volskin/accessor.h"
#include "volskin/errors.h"
#include "volskin/file_util.h"
#include "volskin/glb_sequence.h"
#include "volskin/gltf_reader.h"
#include "volskin/normals.h"
#include "volskin/rig_writer.h"
#include "volskin/skinning.h"
#include "volskin/topology.h"

using namespace volskin;
namespace fs = std::filesystem;

namespace {

struct Input {
  std::string path;
  tinygltf::Model model;
  Character ch;
};

std::unique_ptr<Input> load(const std::string& path) {
  auto in = std::make_unique<Input>();
  in->path = path;
  read_gltf_model(path, in->model);
  in->ch = character_from_model(in->model, path);
  return in;
}

// Rebuilds the Character after the test edited the model in memory.
void reload(Input& in) { in.ch = character_from_model(in.model, in.path); }

double size_of(const Character& ch) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < ch.rest_positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], ch.rest_positions[i]);
    hi[i % 3] = std::max(hi[i % 3], ch.rest_positions[i]);
  }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

std::vector<double> skin_at(const Character& ch, int clip, double t, Pose& pose) {
  sample_clip(ch, clip >= 0 ? &ch.clips[size_t(clip)] : nullptr, t, pose);
  evaluate_skeleton(ch, pose);
  std::vector<double> out(size_t(ch.vertex_count()) * 3);
  skin_positions(ch, pose, out.data());
  return out;
}

std::vector<double> skin_at(const Character& ch, int clip, double t) {
  Pose pose = make_pose(ch);
  return skin_at(ch, clip, t, pose);
}

enum class Pick {
  NearJoints,  // vertices with more than one influence, as the joint weighting moves
  EveryThird,  // a third of the vertices, varying with the frame
};

// A made-up correction: a known world-space displacement of some vertices in
// frame k, a few per mille of the character's size. Frame 1 moves nothing.
std::vector<double> displacement(const Character& ch, size_t k, Pick pick) {
  const uint32_t n = ch.vertex_count();
  std::vector<double> u(size_t(n) * 3, 0.0);
  if (k == 1) return u;
  const double s = 0.004 * size_of(ch) * (1 + 0.1 * double(k));
  const size_t w = size_t(ch.influences_per_vertex);
  for (uint32_t v = 0; v < n; ++v) {
    bool moved;
    if (pick == Pick::NearJoints) {
      double top = 0;
      for (size_t j = 0; j < w; ++j) top = std::max(top, ch.influence_weights[v * w + j]);
      moved = top < 1;
    } else {
      moved = (v + k) % 3 == 0;
    }
    if (!moved) continue;
    u[v * 3] = s * std::cos(double(v) + double(k));
    u[v * 3 + 1] = s * std::sin(0.5 * double(v));
    u[v * 3 + 2] = s * 0.25;
  }
  return u;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// A rig built the way the bake will: skin frame k, displace, map back to bind
// space, set_frame(k).
struct Rig {
  int clip = -1;
  std::vector<double> times;
  std::vector<std::vector<double>> skinned, moved, deltas;  // per frame
  std::unique_ptr<RigWriter> writer;
};

std::unique_ptr<Rig> make_rig(const Input& in, int clip, double fps, Pick pick) {
  auto rig = std::make_unique<Rig>();
  const Character& ch = in.ch;
  rig->clip = clip;
  rig->times = clip >= 0 ? frame_times(ch.clips[size_t(clip)].start, ch.clips[size_t(clip)].end, fps)
                         : std::vector<double>{0.0};
  rig->writer = std::make_unique<RigWriter>(in.model, ch, in.path, clip, rig->times);
  Pose pose = make_pose(ch);
  for (size_t k = 0; k < rig->times.size(); ++k) {
    std::vector<double> skinned = skin_at(ch, clip, rig->times[k], pose);
    const std::vector<double> u = displacement(ch, k, pick);
    std::vector<double> d(u.size(), 0.0), moved = skinned;
    for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
      for (int c = 0; c < 3; ++c) moved[v * 3 + size_t(c)] += u[v * 3 + size_t(c)];
      // False only where the blend is near-singular (twist.glb's candy
      // wrapper at 180 degrees); no replayed test uses such a pose.
      if (u[v * 3] != 0 || u[v * 3 + 1] != 0 || u[v * 3 + 2] != 0) bind_space_delta(ch, pose, v, &u[v * 3], &d[v * 3]);
    }
    rig->writer->set_frame(k, d.data());
    rig->skinned.push_back(std::move(skinned));
    rig->moved.push_back(std::move(moved));
    rig->deltas.push_back(std::move(d));
  }
  return rig;
}

std::string write_scratch(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  write_file_atomic(path, bytes);
  return path;
}

// Replays `glb` with volskin's loader at every t_k: skinning bind + target k
// must give the displaced frame.
void check_replay(const Input& in, const Rig& rig, const std::string& glb_path) {
  const Character rigged = load_character(glb_path);
  REQUIRE(rigged.vertex_count() == in.ch.vertex_count());
  CHECK(rigged.triangles == in.ch.triangles);
  REQUIRE(rigged.instances.size() == in.ch.instances.size());
  for (size_t i = 0; i < rigged.instances.size(); ++i)
    CHECK(rigged.instances[i].morph_target_count ==
          in.ch.instances[i].morph_target_count + int(rig.times.size()));
  const double tol = 1e-6 * size_of(in.ch);
  Pose pose = make_pose(rigged);
  for (size_t k = 0; k < rig.times.size(); ++k) {
    CAPTURE(k);
    CHECK(max_diff(skin_at(rigged, rig.clip, rig.times[k], pose), rig.moved[k]) <= tol);
  }
}

// Between t_k and t_k+1 the viewer blends the two targets linearly: at the
// float32 key midpoint, skinning bind + (d_k + d_k+1) / 2.
void check_midpoints(const Input& in, const Rig& rig, const std::string& glb_path) {
  const Character rigged = load_character(glb_path);
  const double tol = 1e-6 * size_of(in.ch);
  Pose pose = make_pose(in.ch), rpose = make_pose(rigged);
  for (size_t k = 0; k + 1 < rig.times.size(); ++k) {
    CAPTURE(k);
    const double t = 0.5 * (double(float(rig.times[k])) + double(float(rig.times[k + 1])));
    const std::vector<double> base = skin_at(in.ch, rig.clip, t, pose);
    std::vector<double> expected = base, average = base;
    for (uint32_t v = 0; v < in.ch.vertex_count(); ++v) {
      double m[12], d[3];
      blended_matrix(in.ch, pose, v, m);
      for (int c = 0; c < 3; ++c)
        d[c] = 0.5 * (double(float(rig.deltas[k][v * 3 + size_t(c)])) + double(float(rig.deltas[k + 1][v * 3 + size_t(c)])));
      for (int r = 0; r < 3; ++r) {
        expected[v * 3 + size_t(r)] += m[r] * d[0] + m[3 + r] * d[1] + m[6 + r] * d[2];
        average[v * 3 + size_t(r)] += 0.5 * (rig.moved[k][v * 3 + size_t(r)] - rig.skinned[k][v * 3 + size_t(r)] +
                                              rig.moved[k + 1][v * 3 + size_t(r)] - rig.skinned[k + 1][v * 3 + size_t(r)]);
      }
    }
    const std::vector<double> replay = skin_at(rigged, rig.clip, t, rpose);
    CHECK(max_diff(replay, expected) <= tol);
    // "Average-ish": the blended delta, skinned with the pose in between, is
    // near the average displacement (a few per mille of the size at most).
    CHECK(max_diff(replay, average) <= 0.01 * size_of(in.ch));
  }
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;
}

tinygltf::Model parse_glb(const std::string& bytes) {
  REQUIRE(bytes.size() > 20);
  CHECK(std::memcmp(bytes.data(), "glTF", 4) == 0);
  uint32_t length;
  std::memcpy(&length, bytes.data() + 8, 4);
  CHECK(length == bytes.size());
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              unsigned(bytes.size()), "");
  INFO(err);
  REQUIRE(ok);
  return m;
}

std::string image_bytes(const tinygltf::Model& m, int image) {
  const auto& view = m.bufferViews.at(size_t(m.images.at(size_t(image)).bufferView));
  return std::string(reinterpret_cast<const char*>(m.buffers[size_t(view.buffer)].data.data()) + view.byteOffset,
                     view.byteLength);
}

// A frame for the sequence writer: the clip at `t`, displaced like frame k of
// a correction, with its normals.
struct Frame {
  std::vector<double> positions, normals;
};

Frame make_frame(const Input& in, const Topology& topo, int clip, double t, size_t k) {
  Frame f;
  f.positions = skin_at(in.ch, clip, t);
  const std::vector<double> u = displacement(in.ch, k, Pick::NearJoints);
  for (size_t i = 0; i < u.size(); ++i) f.positions[i] += u[i];
  f.normals.resize(f.positions.size());
  std::vector<double> scratch;
  compute_normals(in.ch, topo, f.positions.data(), scratch, f.normals.data());
  return f;
}

// Reads a frame back with tinygltf and checks it against what was written.
void check_frame(const Input& in, const Frame& f, const std::string& bytes) {
  const Character& ch = in.ch;
  const tinygltf::Model m = parse_glb(bytes);
  CHECK(m.skins.empty());
  CHECK(m.animations.empty());
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.meshes[0].primitives.size() == ch.primitives.size());
  for (size_t p = 0; p < ch.primitives.size(); ++p) {
    CAPTURE(p);
    const PrimitiveRange& r = ch.primitives[p];
    const tinygltf::Primitive& prim = m.meshes[0].primitives[p];
    CHECK(prim.mode == TINYGLTF_MODE_TRIANGLES);
    const AccessorData pos = read_accessor(m, prim.attributes.at("POSITION"), "frame", "POSITION");
    const AccessorData nrm = read_accessor(m, prim.attributes.at("NORMAL"), "frame", "NORMAL");
    REQUIRE(pos.count == r.vertex_count);
    REQUIRE(nrm.count == r.vertex_count);
    const tinygltf::Accessor& pa = m.accessors[size_t(prim.attributes.at("POSITION"))];
    REQUIRE(pa.minValues.size() == 3);
    REQUIRE(pa.maxValues.size() == 3);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t position_mismatch = 0, normal_mismatch = 0, uv_mismatch = 0;
    for (uint32_t i = 0; i < r.vertex_count; ++i)
      for (int c = 0; c < 3; ++c) {
        const size_t g = (size_t(r.first_vertex) + i) * 3 + size_t(c);
        const double expected = double(float(f.positions[g]));
        position_mismatch += pos.values[i * 3 + size_t(c)] != expected;
        normal_mismatch += nrm.values[i * 3 + size_t(c)] != double(float(f.normals[g]));
        lo[c] = std::min(lo[c], expected);
        hi[c] = std::max(hi[c], expected);
      }
    CHECK(position_mismatch == 0);
    CHECK(normal_mismatch == 0);
    for (int c = 0; c < 3; ++c) {
      CHECK(pa.minValues[size_t(c)] == lo[c]);
      CHECK(pa.maxValues[size_t(c)] == hi[c]);
    }
    CHECK(prim.attributes.count("TEXCOORD_0") == size_t(r.has_uv));
    if (r.has_uv) {
      const AccessorData uv = read_accessor(m, prim.attributes.at("TEXCOORD_0"), "frame", "TEXCOORD_0");
      REQUIRE(uv.count == r.vertex_count);
      for (size_t i = 0; i < size_t(r.vertex_count) * 2; ++i)
        uv_mismatch += uv.values[i] != double(ch.uvs[size_t(r.first_vertex) * 2 + i]);
      CHECK(uv_mismatch == 0);
    }
    const AccessorData ind = read_accessor(m, prim.indices, "frame", "indices");
    REQUIRE(ind.count == size_t(r.triangle_count) * 3);
    const int expected_type = r.vertex_count <= 255 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
                              : r.vertex_count <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                                         : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    CHECK(ind.component_type == expected_type);
    size_t index_mismatch = 0;
    for (size_t i = 0; i < ind.count; ++i)
      index_mismatch += uint32_t(ind.values[i]) + r.first_vertex != ch.triangles[size_t(r.first_triangle) * 3 + i];
    CHECK(index_mismatch == 0);
    const int material = in.model.meshes[size_t(r.mesh)].primitives[size_t(r.primitive)].material;
    CHECK((prim.material >= 0) == (material >= 0));
    if (material >= 0) CHECK(m.materials.at(size_t(prim.material)).name == in.model.materials[size_t(material)].name);
  }
}

std::string base64(const std::string& in) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// CesiumMan with its texture as a data: URI, which tinygltf drops on loading:
// the writers must find it in the file again.
std::string cesium_with_data_uri_image(const std::string& dir) {
  const std::string src = test::asset("CesiumMan/glTF");
  fs::copy_file(src + "/CesiumMan_data.bin", dir + "/CesiumMan_data.bin", fs::copy_options::overwrite_existing);
  std::string text = read_file(src + "/CesiumMan.gltf");
  const std::string uri = "\"CesiumMan_img0.jpg\"";
  const size_t at = text.find(uri);
  REQUIRE(at != std::string::npos);
  text.replace(at, uri.size(), "\"data:image/jpeg;base64," + base64(read_file(src + "/CesiumMan_img0.jpg")) + "\"");
  return write_scratch(dir, "CesiumMan_data_uri.gltf", text);
}

// Writes every kind of .glb the tests check into `dir`; returns the paths.
std::vector<std::string> write_all(const std::string& dir) {
  std::vector<std::string> files;
  auto sequence = [&](const std::string& path, const std::string& name, int clip) {
    const auto in = load(path);
    const Topology topo = build_topology(in->ch);
    const GlbSequenceWriter writer(in->model, in->ch, in->path);
    const double t = clip >= 0 ? 0.5 * (in->ch.clips[size_t(clip)].start + in->ch.clips[size_t(clip)].end) : 0;
    const Frame f = make_frame(*in, topo, clip, t, 3);
    std::string bytes;
    writer.format(f.positions.data(), f.normals.data(), bytes);
    files.push_back(write_scratch(dir, name + "_frame.glb", bytes));
  };
  auto rig = [&](Input& in, const std::string& name, int clip, double fps, Pick pick) {
    const auto r = make_rig(in, clip, fps, pick);
    files.push_back(write_scratch(dir, name + "_rig.glb", r->writer->finish()));
    files.push_back(write_scratch(dir, name + "_rig_dense.glb", r->writer->finish(MorphStorage::Dense)));
    files.push_back(write_scratch(dir, name + "_rig_smallest.glb", r->writer->finish(MorphStorage::Smallest)));
  };
  sequence(test::testdata("elbow.gltf"), "elbow", 0);
  sequence(test::testdata("creature.gltf"), "creature", 0);
  rig(*load(test::testdata("elbow.gltf")), "elbow", 0, 30, Pick::NearJoints);
  rig(*load(test::testdata("creature.gltf")), "creature", 0, 30, Pick::NearJoints);
  rig(*load(test::testdata("twist.glb")), "twist", 0, 30, Pick::NearJoints);
  rig(*load(test::testdata("features/morph.gltf")), "morph", 0, 10, Pick::EveryThird);
  rig(*load(test::testdata("features/sparse.gltf")), "sparse", 0, 10, Pick::EveryThird);
  rig(*load(test::testdata("features/two_skins.gltf")), "two_skins", 0, 10, Pick::EveryThird);
  rig(*load(test::testdata("features/bind_only.gltf")), "bind_only", -1, 30, Pick::EveryThird);
  {
    auto in = load(test::testdata("features/morph.gltf"));
    in->model.animations[0].samplers[0].interpolation = "STEP";
    in->model.animations.push_back(in->model.animations[0]);
    in->model.animations.back().name = "second";
    reload(*in);
    rig(*in, "morph_step", 0, 10, Pick::EveryThird);
  }
  if (test::shared_assets_available("validating CesiumMan and Fox outputs")) {
    sequence(test::asset("CesiumMan/glTF/CesiumMan.gltf"), "CesiumMan", 0);
    sequence(cesium_with_data_uri_image(dir), "CesiumMan_data_uri", 0);
    sequence(test::asset("Fox/glTF-Binary/Fox.glb"), "Fox", 1);
    rig(*load(test::asset("CesiumMan/glTF/CesiumMan.gltf")), "CesiumMan", 0, 30, Pick::NearJoints);
    rig(*load(test::asset("Fox/glTF-Binary/Fox.glb")), "Fox", 1, 30, Pick::NearJoints);
  }
  return files;
}

std::string validator_dir() {
  const char* env = std::getenv("VOLSKIN_VALIDATOR_DIR");
  return env && *env ? env : VOLSKIN_VALIDATOR_DIR;
}

}  // namespace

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
    const GlbSequenceWriter writer(in->model, in->ch, in->path);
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
  const GlbSequenceWriter writer(in->model, in->ch, in->path);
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
  const GlbSequenceWriter writer(in->model, in->ch, in->path);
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
    const GlbSequenceWriter writer(in->model, in->ch, in->path);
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
  const GlbSequenceWriter writer(in->model, in->ch, in->path);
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
  REQUIRE(prim.targets.size() == 9);
  const tinygltf::Accessor& t0 = m.accessors[size_t(prim.targets[0].at("POSITION"))];
  const tinygltf::Accessor& t1 = m.accessors[size_t(prim.targets[1].at("POSITION"))];
  CHECK(t0.sparse.isSparse);
  CHECK(t0.bufferView == -1);
  CHECK(t0.sparse.count == 175);
  CHECK(t1.sparse.count == 1);  // the frame without correction
  CHECK(t0.minValues.size() == 3);

  // Different frames set from several threads give the same file.
  RigWriter threaded(in->model, in->ch, in->path, 0, rig->times);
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
    REQUIRE(m.meshes[0].weights.size() == 2 + 11);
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
  const RigWriter writer(in->model, in->ch, in->path, 0, {0.5});
  REQUIRE(writer.warnings().size() == 1);
  CHECK(writer.warnings()[0].find("no_such_image.jpg") != std::string::npos);
  const tinygltf::Model m = parse_glb(writer.finish());
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].uri == "no_such_image.jpg");
  CHECK(m.images[0].bufferView == -1);
}

TEST_CASE("rig: frame times that collide in float32 are refused") {
  const auto in = load(test::testdata("elbow.gltf"));
  CHECK_THROWS_AS(RigWriter(in->model, in->ch, in->path, 0, {0.5, 0.5 + 1e-12}), InputError);
}

TEST_CASE("every glb written passes the Khronos glTF-Validator with zero errors") {
  const std::string dir = validator_dir();
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    std::cout << "SKIPPED: glTF-Validator check: node is not installed (scripts/install_validator.sh)\n";
    return;
  }
  if (!fs::exists(dir + "/node_modules/gltf-validator/package.json")) {
    std::cout << "SKIPPED: glTF-Validator check: gltf-validator is not installed in " << dir
              << "/node_modules (scripts/install_validator.sh)\n";
    return;
  }
  const std::string out = test::scratch_dir("validator");
  const std::vector<std::string> files = write_all(out);
  std::string cmd = "VOLSKIN_VALIDATOR_DIR=\"" + dir + "\" node \"" + std::string(VOLSKIN_SCRIPTS) +
                    "/validate_gltf.mjs\"";
  for (const auto& f : files) cmd += " \"" + f + "\"";
  cmd += " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string report;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) report.append(buf, n);
  const int status = pclose(pipe);
  std::cout << report;
  INFO(report);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  // One summary line per file.
  size_t lines = 0;
  for (const auto& f : files) lines += report.find(f + ": errors 0,") != std::string::npos;
  CHECK(lines == files.size());
}
