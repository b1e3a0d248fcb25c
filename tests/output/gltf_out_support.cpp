// Shared by the glb frame, rig and validator tests: characters with their
// parsed documents, made-up corrections, rigs built as the bake builds them,
// and read-back checks.
#include "output/gltf_out_support.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "gltf/accessor.h"
#include "gltf/model.h"
#include "gltf/reader.h"
#include "mesh/normals.h"
#include "output/glb_sequence.h"
#include "rig/skinning.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/gltf.h"

namespace fs = std::filesystem;

namespace gltf_test {

Input::Input(const std::string& p) : path(p), doc(std::make_shared<GltfDocument>()), model(model_of(*doc)) {
  doc->path = path;
  read_gltf_model(path, model);
  reload(*this);
}

std::unique_ptr<Input> load(const std::string& path) { return std::make_unique<Input>(path); }

void reload(Input& in) {
  in.ch = character_from_model(in.model, in.path);
  in.ch.document = in.doc;
}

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

std::unique_ptr<Rig> make_rig(const Input& in, int clip, double fps, Pick pick) {
  auto rig = std::make_unique<Rig>();
  const Character& ch = in.ch;
  rig->clip = clip;
  rig->times = clip >= 0 ? frame_times(ch.clips[size_t(clip)].start, ch.clips[size_t(clip)].end, fps)
                         : std::vector<double>{0.0};
  rig->writer = std::make_unique<RigWriter>(ch, clip, rig->times);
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
  // One target per frame that moves one of the node's vertices in float32
  // (the made-up corrections differ from frame to frame; frame 1 moves none).
  for (size_t i = 0; i < rigged.instances.size(); ++i) {
    const Instance& inst = in.ch.instances[i];
    int moving = 0;
    for (const auto& d : rig.deltas)
      moving += std::any_of(d.begin() + long(inst.first_vertex) * 3,
                            d.begin() + long(inst.first_vertex + inst.vertex_count) * 3,
                            [](double x) { return float(x) != 0; });
    CHECK(rigged.instances[i].morph_target_count == inst.morph_target_count + moving);
  }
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

namespace {

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;
}

}  // namespace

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

Frame make_frame(const Input& in, const Topology& topo, int clip, double t, size_t k) {
  Frame f;
  f.positions = skin_at(in.ch, clip, t);
  const std::vector<double> u = displacement(in.ch, k, Pick::NearJoints);
  for (size_t i = 0; i < u.size(); ++i) f.positions[i] += u[i];
  f.normals.resize(f.positions.size());
  std::vector<double> scratch;
  compute_vertex_normals(topo, in.ch.triangles.data(), in.ch.triangle_count(), f.positions.data(), scratch, f.normals.data());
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
    const GlbSequenceWriter writer(in->ch);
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
  // --format vat's mesh.glb: the rest mesh with TEXCOORD_1 (and a zero
  // TEXCOORD_0 where the input has none, as in two_skins).
  auto vat = [&](const std::string& path, const std::string& name) {
    BakeOptions o;
    o.output_dir = (fs::path(dir) / (name + "_vat")).string();
    o.format = OutputFormat::Vat;
    o.force = true;
    o.exact_check = ExactCheck::Off;
    bake(load_character(path), o);
    files.push_back(o.output_dir + "/mesh.glb");
  };
  sequence(test::testdata("elbow.gltf"), "elbow", 0);
  sequence(test::testdata("creature.gltf"), "creature", 0);
  vat(test::testdata("elbow.gltf"), "elbow");
  vat(test::testdata("creature.gltf"), "creature");
  vat(test::testdata("features/two_skins.gltf"), "two_skins");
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
    vat(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"), "CesiumMan");
    rig(*load(test::asset("CesiumMan/glTF/CesiumMan.gltf")), "CesiumMan", 0, 30, Pick::NearJoints);
    rig(*load(test::asset("Fox/glTF-Binary/Fox.glb")), "Fox", 1, 30, Pick::NearJoints);
  }
  return files;
}

std::string validator_dir() {
  const char* env = std::getenv("VOLSKIN_VALIDATOR_DIR");
  return env && *env ? env : VOLSKIN_VALIDATOR_DIR;
}

}  // namespace gltf_test
