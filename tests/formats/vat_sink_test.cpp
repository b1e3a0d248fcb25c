// --format vat end to end, at library level: bake, then rebuild every frame
// from mesh.glb + positions.exr + vat.json exactly as docs/FORMATS.md tells an
// engine to (the texel from TEXCOORD_1 and the frame's row offset, never from
// the vertex index) and compare it with an OBJ bake of the same options,
// within docs/FORMATS.md's bound; the CSV measures the rebuilt frames exactly;
// frames written in any order give the same bytes; the height warning,
// power-of-two padding, refusals and --force.
#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "gltf/accessor.h"
#include "gltf/reader.h"
#include "mesh/exact_volume.h"
#include "mesh/normals.h"
#include "formats/vat/exr_read.h"
#include "output/obj_reader.h"
#include "formats/vat/vat_layout.h"
#include "formats/vat/vat_reader.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;
using namespace volskin;
using json = nlohmann::json;

namespace {

// A VAT folder read the way docs/FORMATS.md's shaders read it.
struct Rebuilt {
  json desc;
  std::vector<float> rest, uv;                 // mesh.glb POSITION, TEXCOORD_1
  std::vector<std::vector<float>> positions;   // per frame: rest + texel (offset) or texel, in float32
  std::vector<std::vector<float>> normals;     // per frame: the normal texel's RGB (empty without normals.exr)
  ExrInfo info;
};

void append_attribute(const tinygltf::Model& m, int accessor, std::vector<float>& out) {
  const AccessorData a = read_accessor(m, accessor, "mesh.glb", "attribute");
  for (double v : a.values) out.push_back(float(v));
}

Rebuilt rebuild(const std::string& dir) {
  Rebuilt r;
  r.desc = json::parse(read_file(dir + "/vat.json"));
  tinygltf::Model m;
  read_gltf_model(dir + "/mesh.glb", m);
  for (const auto& node : m.nodes)
    if (node.mesh >= 0)
      for (const auto& prim : m.meshes[size_t(node.mesh)].primitives) {
        append_attribute(m, prim.attributes.at("POSITION"), r.rest);
        append_attribute(m, prim.attributes.at("TEXCOORD_1"), r.uv);
      }
  const uint32_t w = r.desc["width"], h = r.desc["height"], rows = r.desc["rows_per_frame"];
  const uint32_t frames = r.desc["frame_count"];
  const bool offset = r.desc["encoding"] == "offset";
  const ExrImage pos = read_exr_rgba(dir + "/" + r.desc["files"]["positions"].get<std::string>());
  ExrImage nrm;
  if (!r.desc["files"]["normals"].is_null())
    nrm = read_exr_rgba(dir + "/" + r.desc["files"]["normals"].get<std::string>());
  r.info = pos.info;
  const size_t n = r.rest.size() / 3;
  for (uint32_t k = 0; k < frames; ++k) {
    std::vector<float> p(n * 3), q(nrm.rgba.empty() ? 0 : n * 3);
    for (size_t i = 0; i < n; ++i) {
      // GLSL: ivec2(a_vat_uv * vec2(size)) + ivec2(0, u_frame * u_rows_per_frame)
      const int c = int(r.uv[2 * i] * float(w)), row = int(r.uv[2 * i + 1] * float(h)) + int(k * rows);
      const float* t = &pos.rgba[4 * (size_t(row) * w + size_t(c))];
      REQUIRE(t[3] == 1.0f);
      for (int a = 0; a < 3; ++a) p[3 * i + a] = offset ? r.rest[3 * i + a] + t[a] : t[a];
      if (!q.empty())
        for (int a = 0; a < 3; ++a) q[3 * i + a] = nrm.rgba[4 * (size_t(row) * w + size_t(c)) + a];
    }
    r.positions.push_back(std::move(p));
    r.normals.push_back(std::move(q));
  }
  return r;
}

BakeSummary bake_to(const Character& ch, const std::string& dir, OutputFormat format, const VatOptions& vat,
                    double fps = 30, unsigned threads = 0, bool oracle = true) {
  BakeOptions o;
  o.exact_check = oracle ? ExactCheck::Fast : ExactCheck::Off;
  o.output_dir = dir;
  o.format = format;
  o.vat = vat;
  o.fps = fps;
  o.threads = threads;
  o.force = true;
  return bake(ch, o);
}

struct Figures {
  double max_error = 0, worst_ratio = 0, max_drift = 0, max_exact_drift = 0;
};

// One character, one set of VAT options: rebuild, compare with the OBJ
// frames, check the CSV and the normals; returns the measured figures.
Figures check_against_obj(const Character& ch, const std::string& name, const VatOptions& vat, const ObjMesh* obj_frames,
                          size_t frames, bool recheck_cgal) {
  const std::string dir = test::scratch_dir("vat_" + name);
  const BakeSummary s = bake_to(ch, dir, OutputFormat::Vat, vat);
  REQUIRE(s.frames == frames);
  const Rebuilt r = rebuild(dir);
  const Topology topo = build_topology(ch, {.close_holes = BakeOptions{}.close_holes});  // the bake's parts
  const size_t n = ch.vertex_count();
  REQUIRE(r.rest.size() == n * 3);
  REQUIRE(r.positions.size() == frames);
  CHECK(r.info.compression == "zip");
  CHECK_FALSE(r.info.tiled);
  CHECK(r.info.increasing_y);
  CHECK(r.info.half == (vat.precision == ExrPrecision::Half));
  CHECK(r.desc["vertex_count"] == n);
  CHECK(r.desc["frame_count"] == frames);
  CHECK(r.desc["start_time"].get<double>() == s.rows.front().time);
  CHECK(r.desc["end_time"].get<double>() == s.rows.back().time);
  const VatBake opened = open_vat_bake(dir);
  const bool offset = vat.encoding == VatEncoding::Offset;
  Figures f;
  size_t out_of_bound = 0, bad_volume = 0, bad_normal = 0, reader_differs = 0;
  ExactVolume oracle(topo);
  std::vector<double> p(n * 3), welded(size_t(topo.welded_count()) * 3), per(topo.closed_components.size()),
      normals(n * 3), scratch;
  for (size_t k = 0; k < frames; ++k) {
    for (size_t c = 0; c < n * 3; ++c) {
      p[c] = double(r.positions[k][c]);
      const double exact = obj_frames[k].positions[c];
      const double d = offset ? exact - double(r.rest[c]) : exact;
      // docs/FORMATS.md: the texel's rounding, plus the shader's float32 addition.
      const double add = offset ? std::ldexp(std::fabs(p[c]), -24) * (1 + std::ldexp(1.0, -22)) : 0;
      const double bound = vat_texel_error_bound(d, vat.precision) + add;
      const double err = std::fabs(p[c] - exact);
      out_of_bound += err > bound;
      f.max_error = std::max(f.max_error, err);
      f.worst_ratio = std::max(f.worst_ratio, err / bound);
    }
    reader_differs += read_vat_frame(opened, k).positions != p;
    // The report measured these positions, not the doubles.
    gather_welded(topo, p.data(), welded.data());
    double volume = 0;
    for (uint32_t ci : topo.closed_components) volume += component_volume(topo, topo.components[ci], welded.data());
    const FrameRow& row = s.rows[k];
    bad_volume += volume != row.corrected_volume;
    if (recheck_cgal && !topo.closed_components.empty())
      bad_volume += oracle.compute(welded.data(), per.data()) != row.exact_volume;
    f.max_drift = std::max(f.max_drift, std::fabs(row.corrected_drift));
    f.max_exact_drift = std::max(f.max_exact_drift, std::fabs(row.exact_drift));
    if (!vat.normals) continue;
    compute_vertex_normals(topo, ch.triangles.data(), ch.triangle_count(), p.data(), scratch, normals.data());
    for (size_t c = 0; c < n * 3; ++c) bad_normal += double(r.normals[k][c]) != round_to_precision(normals[c], vat.precision);
  }
  CHECK(out_of_bound == 0);
  CHECK(bad_volume == 0);
  CHECK(bad_normal == 0);
  CHECK(reader_differs == 0);
  CHECK(fs::exists(dir + "/normals.exr") == vat.normals);
  CHECK(r.desc["files"]["normals"].is_null() == !vat.normals);
  return f;
}

// `small`: also padding and no normals, and CGAL again on every rebuilt
// frame (the bake's own oracle ran on the same positions; this is slow on
// the larger Khronos characters).
void check_character(const std::string& path, const std::string& name, bool small) {
  const Character ch = load_character(path);
  const std::string obj_dir = test::scratch_dir("vat_obj_" + name);
  const BakeSummary obj = bake_to(ch, obj_dir, OutputFormat::Obj, {}, 30, 0, false);  // its positions are what counts
  std::vector<ObjMesh> frames;
  char file[32];
  for (size_t k = 0; k < obj.frames; ++k) {
    std::snprintf(file, sizeof file, "/frame_%04zu.obj", k);
    frames.push_back(read_obj(obj_dir + file));
  }
  struct Case {
    const char* what;
    VatOptions vat;
  };
  const Case cases[] = {
      {"offset_half", {}},
      {"offset_float", {.precision = ExrPrecision::Float}},
      {"absolute_half", {.encoding = VatEncoding::Absolute}},
      {"absolute_float", {.encoding = VatEncoding::Absolute, .precision = ExrPrecision::Float}},
      {"pot_narrow_no_normals", {.normals = false, .max_width = 100, .power_of_two = true}},
  };
  for (const Case& c : cases) {
    if (!small && !c.vat.normals) continue;
    CAPTURE(name);
    const std::string what = c.what;
    CAPTURE(what);
    const Figures f = check_against_obj(ch, name + "_" + c.what, c.vat, frames.data(), frames.size(), small);
    MESSAGE(name << " " << std::string(c.what) << ": max |rebuilt - OBJ| " << f.max_error << " (" << f.worst_ratio
                 << " of its bound); max |drift| " << f.max_drift << ", CGAL " << f.max_exact_drift
                 << " (OBJ: " << obj.max_abs_drift << ")");
  }
}

}  // namespace

TEST_CASE("vat: every frame rebuilt from mesh.glb, positions.exr and vat.json is the OBJ bake within the bound") {
  check_character(test::testdata("elbow.gltf"), "elbow", true);
  check_character(test::testdata("twist.glb"), "twist", true);
  check_character(test::testdata("creature.gltf"), "creature", true);
}

TEST_CASE("vat: Khronos characters rebuilt within the bound") {
  if (!test::shared_assets_available("VAT bakes of Khronos characters")) return;
  check_character(test::asset("CesiumMan/glTF-Binary/CesiumMan.glb"), "cesium", false);
}

TEST_CASE("vat: frames written in any order, from any number of threads, give the same bytes") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const Topology topo = build_topology(ch);
  const std::vector<double> times = frame_times(ch.clips[0].start, ch.clips[0].end, 5);  // 6 frames
  auto write = [&](const std::string& dir, const std::vector<size_t>& order) {
    const std::unique_ptr<FrameSink> sink =
        make_frame_sink({.format = OutputFormat::Vat, .output_dir = dir, .character = &ch, .times = times, .clip = 0,
                         .topology = &topo, .fps = 5});
    EvaluatorOptions eo;
    eo.quantize = [&](double* p) { sink->quantize(p); };
    FrameEvaluator eval(ch, topo, nullptr, eo);
    FrameRow row;
    std::string scratch;
    for (size_t k : order) {
      eval.evaluate(&ch.clips[0], times[k], row);
      sink->write({k, times[k], eval.positions().data(), eval.normals().data(), nullptr}, scratch);
    }
    sink->finish();
  };
  const std::string in_order = test::scratch_dir("vat_order_a"), shuffled = test::scratch_dir("vat_order_b");
  write(in_order, {0, 1, 2, 3, 4, 5});
  write(shuffled, {3, 1, 5, 4, 0, 2});
  for (const char* f : {"positions.exr", "normals.exr", "mesh.glb", "vat.json"})
    CHECK_MESSAGE(read_file(in_order + "/" + f) == read_file(shuffled + "/" + f), f);

  const std::string one = test::scratch_dir("vat_threads_1"), three = test::scratch_dir("vat_threads_3");
  bake_to(ch, one, OutputFormat::Vat, {}, 60, 1);
  bake_to(ch, three, OutputFormat::Vat, {}, 60, 3);
  for (const char* f : {"positions.exr", "normals.exr", "mesh.glb", "vat.json", "volume.csv"})
    CHECK_MESSAGE(read_file(one + "/" + f) == read_file(three + "/" + f), f);
}

TEST_CASE("vat: over 8192 rows a warning says how many frames fit, and power of two pads W and H") {
  const Character ch = load_character(test::testdata("elbow.gltf"));  // 1075 vertices
  // 16 texels a row: R = 68 rows a frame, 151 frames = 10268 rows.
  const BakeSummary s = bake_to(ch, test::scratch_dir("vat_tall"), OutputFormat::Vat, {.max_width = 16}, 150);
  std::string found;
  for (const std::string& w : s.warnings)
    if (w.find("16 x 10268") != std::string::npos) found = w;
  CHECK(found.find("120 of the 151 frames fit") != std::string::npos);

  const std::string dir = test::scratch_dir("vat_pot");
  bake_to(ch, dir, OutputFormat::Vat, {.max_width = 1000, .power_of_two = true});
  const json d = json::parse(read_file(dir + "/vat.json"));
  CHECK(d["width"] == 512);  // the largest power of two within 1000 (1075 would pad to 2048)
  CHECK(d["rows_per_frame"] == 3);
  CHECK(d["used_height"] == 93);
  CHECK(d["height"] == 128);
  const ExrInfo info = read_exr_info(dir + "/positions.exr");
  CHECK(info.width == 512);
  CHECK(info.height == 128);
}

TEST_CASE("vat: --force replaces every file of an earlier bake, and refusals leave nothing behind") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("vat_force");
  bake_to(ch, dir, OutputFormat::Vat, {});
  for (const char* f : {"positions.exr", "normals.exr", "mesh.glb", "vat.json"}) CHECK(fs::exists(dir + "/" + f));
  bake_to(ch, dir, OutputFormat::Vat, {.normals = false});
  CHECK_FALSE(fs::exists(dir + "/normals.exr"));
  bake_to(ch, dir, OutputFormat::Obj, {});
  for (const char* f : {"positions.exr", "mesh.glb", "vat.json"}) CHECK_FALSE(fs::exists(dir + "/" + f));
  CHECK(fs::exists(dir + "/frame_0000.obj"));

  // 10 km out: absolute positions in half are noise (refused while writing),
  // and at 70 km they do not fit half at all (refused before measuring).
  // The character is moved in bind space only, so bake just frame 0 (the
  // bind pose: 0.4 fps over the 1 s clip), which stays where it was put.
  for (double shift : {1e4, 7e4}) {
    Character far = ch;
    for (size_t i = 0; i < far.rest_positions.size(); i += 3) far.rest_positions[i] += shift;
    const std::string out = test::scratch_dir("vat_far");
    CHECK_THROWS_WITH_AS(bake_to(far, out, OutputFormat::Vat, {.encoding = VatEncoding::Absolute}, 0.4),
                         doctest::Contains(shift < 5e4 ? "the texture would be noise" : "beyond half precision's range"),
                         OutputError);
    CHECK(fs::is_empty(out));
    // Offsets from the rest position stay small wherever the character is.
    const BakeSummary s = bake_to(far, out, OutputFormat::Vat, {}, 0.4);
    CHECK(s.frames == 1);
    CHECK(fs::exists(out + "/vat.json"));
  }
}

TEST_CASE("vat: an interrupted bake leaves no texture, temporary file or vat.json behind") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("vat_cancel");
  std::atomic<bool> cancel{false};
  BakeOptions o;
  o.output_dir = dir;
  o.format = OutputFormat::Vat;
  o.threads = 2;
  o.cancel = &cancel;
  CHECK_THROWS_AS(bake(ch, o, [&](size_t done, size_t) { cancel = done >= 3; }), Interrupted);
  CHECK(fs::is_empty(dir));
}
