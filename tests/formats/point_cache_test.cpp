// --format pc2 / mdd at library level: the cache's header and byte order read
// by hand, every value the OBJ bake's frame at float32, mesh.obj the rest pose
// in the same vertex order, a frame range's start frame and times, refusals,
// nothing left by an interrupted bake; and --up / --scale (OutputAxes) on
// obj, the point cache and the rig's root node, the report in input units.
#include <doctest/doctest.h>
#include <tiny_gltf.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "gltf/reader.h"
#include "output/obj_reader.h"
#include "formats/pc2mdd/point_cache_format.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/diff.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

BakeSummary bake_to(const Character& ch, const std::string& dir, OutputFormat format, OutputAxes axes = {},
                    const std::string& frames = "") {
  BakeOptions o;
  o.output_dir = dir;
  o.format = format;
  o.axes = axes;
  o.force = true;
  if (frames == "3:6") o.first_frame = 3, o.last_frame = 6;
  return bake(ch, o);
}

// The OBJ frames of a bake folder, by index.
std::vector<ObjMesh> obj_frames(const std::string& dir, size_t first, size_t count) {
  std::vector<ObjMesh> out;
  for (size_t k = first; k < first + count; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04zu.obj", k);
    out.push_back(read_obj(dir + name));
  }
  return out;
}

uint32_t le32(const std::string& b, size_t at) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= uint32_t(uint8_t(b[at + size_t(i)])) << (8 * i);
  return u;
}
uint32_t be32(const std::string& b, size_t at) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= uint32_t(uint8_t(b[at + size_t(i)])) << (24 - 8 * i);
  return u;
}
float as_float(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

// Every cache value is the OBJ frame's double rounded to float32, in glTF order.
void check_values(const PointCache& c, const std::vector<ObjMesh>& frames) {
  REQUIRE(c.frames.size() == frames.size());
  size_t differ = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    REQUIRE(c.frames[k].size() == frames[k].positions.size());
    for (size_t i = 0; i < c.frames[k].size(); ++i) differ += c.frames[k][i] != float(frames[k].positions[i]);
  }
  CHECK(differ == 0);
}

}  // namespace

TEST_CASE("point cache: pc2 and mdd hold the OBJ bake's frames at float32, in their byte orders, beside mesh.obj") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string obj = test::scratch_dir("pc_obj"), pc2 = test::scratch_dir("pc_pc2"),
                    mdd = test::scratch_dir("pc_mdd");
  const BakeSummary s = bake_to(ch, obj, OutputFormat::Obj);
  const BakeSummary s2 = bake_to(ch, pc2, OutputFormat::Pc2);
  const BakeSummary s3 = bake_to(ch, mdd, OutputFormat::Mdd);
  REQUIRE(s.frames > 2);
  CHECK(s2.output == pc2 + "/mesh.pc2");
  const std::vector<ObjMesh> frames = obj_frames(obj, 0, s.frames);
  const uint32_t n = ch.vertex_count();

  const std::string b2 = read_file(pc2 + "/mesh.pc2");
  CHECK(b2.compare(0, 12, std::string("POINTCACHE2\0", 12)) == 0);
  CHECK(le32(b2, 12) == 1);
  CHECK(le32(b2, 16) == n);
  CHECK(as_float(le32(b2, 20)) == 0.0f);  // start frame
  CHECK(as_float(le32(b2, 24)) == 1.0f);  // sample rate
  CHECK(le32(b2, 28) == s.frames);
  CHECK(b2.size() == 32 + size_t(s.frames) * n * 12);
  CHECK(as_float(le32(b2, 32)) == float(frames[0].positions[0]));  // little-endian values
  check_values(parse_point_cache(PointCacheKind::Pc2, b2, "mesh.pc2"), frames);

  const std::string b3 = read_file(mdd + "/mesh.mdd");
  CHECK(be32(b3, 0) == s.frames);
  CHECK(be32(b3, 4) == n);
  for (size_t k = 0; k < s.frames; ++k) CHECK(as_float(be32(b3, 8 + 4 * k)) == float(s.rows[k].time));
  CHECK(b3.size() == 8 + 4 * size_t(s.frames) + size_t(s.frames) * n * 12);
  CHECK(as_float(be32(b3, 8 + 4 * s.frames + 4)) == float(frames[0].positions[1]));  // big-endian values
  check_values(parse_point_cache(PointCacheKind::Mdd, b3, "mesh.mdd"), frames);

  // The mesh: the rest pose, the character's vertices and faces in glTF order.
  const ObjMesh mesh = read_obj(pc2 + "/mesh.obj");
  CHECK(mesh.positions == ch.rest_positions);
  CHECK(mesh.triangles == ch.triangles);
  CHECK(mesh.normals.empty());
  CHECK(read_file(pc2 + "/mesh.obj") == read_file(mdd + "/mesh.obj"));  // the same mesh for both
  // The report measures the float32 frames: the same as a glb bake's.
  const BakeSummary glb = bake_to(ch, test::scratch_dir("pc_glb"), OutputFormat::Glb);
  for (size_t k = 0; k < s.frames; ++k) CHECK(s2.rows[k].exact_volume == glb.rows[k].exact_volume);
}

TEST_CASE("point cache: a frame range starts the PC2 at its first frame and the MDD at its times") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string obj = test::scratch_dir("pc_range_obj"), pc2 = test::scratch_dir("pc_range_pc2"),
                    mdd = test::scratch_dir("pc_range_mdd");
  const BakeSummary s = bake_to(ch, obj, OutputFormat::Obj, {}, "3:6");
  bake_to(ch, pc2, OutputFormat::Pc2, {}, "3:6");
  bake_to(ch, mdd, OutputFormat::Mdd, {}, "3:6");
  REQUIRE(s.frames == 4);
  const PointCache c2 = parse_point_cache(PointCacheKind::Pc2, read_file(pc2 + "/mesh.pc2"), "pc2");
  CHECK(c2.start_frame == 3.0f);
  check_values(c2, obj_frames(obj, 3, 4));
  const PointCache c3 = parse_point_cache(PointCacheKind::Mdd, read_file(mdd + "/mesh.mdd"), "mdd");
  REQUIRE(c3.times.size() == 4);
  CHECK(c3.times[0] == float(s.rows[0].time));
  CHECK(c3.times[0] > 0.0f);
  check_values(c3, obj_frames(obj, 3, 4));
}

TEST_CASE("point cache: a frame list is refused, a cut-off cache is named, an interrupted bake leaves nothing") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions o;
  o.output_dir = test::scratch_dir("pc_list");
  o.format = OutputFormat::Mdd;
  o.frames = {1, 3};
  CHECK_THROWS_AS(bake(ch, o), OptionError);
  const std::string dir = test::scratch_dir("pc_cut");
  bake_to(ch, dir, OutputFormat::Pc2);
  const std::string bytes = read_file(dir + "/mesh.pc2");
  CHECK_THROWS_WITH_AS(parse_point_cache(PointCacheKind::Pc2, bytes.substr(0, bytes.size() - 4), "cut.pc2"),
                       doctest::Contains("cut.pc2"), InputError);
  CHECK_THROWS_AS(parse_point_cache(PointCacheKind::Pc2, "POINTCACHE3", "x.pc2"), InputError);

  const std::string stopped = test::scratch_dir("pc_cancel");
  std::atomic<bool> cancel{false};
  BakeOptions c;
  c.output_dir = stopped;
  c.format = OutputFormat::Pc2;
  c.threads = 2;
  c.cancel = &cancel;
  CHECK_THROWS_AS(bake(ch, c, [&](size_t done, size_t) { cancel = done >= 3; }), Interrupted);
  CHECK(fs::is_empty(stopped));
}

TEST_CASE("axes: --up z --scale 100 maps obj and pc2 positions and normals, the report stays in input units") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const OutputAxes axes{true, 100};
  const std::string plain = test::scratch_dir("axes_plain"), obj = test::scratch_dir("axes_obj"),
                    pc2 = test::scratch_dir("axes_pc2");
  const BakeSummary s = bake_to(ch, plain, OutputFormat::Obj);
  const BakeSummary so = bake_to(ch, obj, OutputFormat::Obj, axes);
  const BakeSummary sp = bake_to(ch, pc2, OutputFormat::Pc2, axes);
  const std::vector<ObjMesh> a = obj_frames(plain, 0, s.frames), b = obj_frames(obj, 0, s.frames);
  std::vector<ObjMesh> mapped = a;
  size_t off = 0, normals_off = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    for (size_t i = 0; i < a[k].positions.size(); i += 3) {
      const double* p = &a[k].positions[i];
      const double want[3] = {100 * p[0], 100 * -p[2], 100 * p[1]};
      for (int c = 0; c < 3; ++c) {
        off += b[k].positions[i + size_t(c)] != want[c];
        mapped[k].positions[i + size_t(c)] = want[c];
      }
      const double* n = &a[k].normals[i];
      normals_off += b[k].normals[i] != n[0] || b[k].normals[i + 1] != -n[2] || b[k].normals[i + 2] != n[1];
    }
  }
  CHECK(off == 0);
  CHECK(normals_off == 0);
  for (size_t k = 0; k < s.frames; ++k) {
    CHECK(so.rows[k].exact_volume == s.rows[k].exact_volume);  // the report's volumes: input units, unchanged
    CHECK(sp.rows[k].exact_volume == doctest::Approx(s.rows[k].exact_volume).epsilon(1e-6));
  }
  check_values(parse_point_cache(PointCacheKind::Pc2, read_file(pc2 + "/mesh.pc2"), "pc2"), mapped);
  const ObjMesh mesh = read_obj(pc2 + "/mesh.obj");
  REQUIRE(mesh.positions.size() == ch.rest_positions.size());
  CHECK(mesh.positions[1] == -100 * ch.rest_positions[2]);
  CHECK(read_file(pc2 + "/mesh.obj").find("up z, scale 100\n") != std::string::npos);
}

TEST_CASE("axes: the rig gets one root node with the turn and the scale, and bad scales are refused") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("axes_rig");
  const BakeSummary s = bake_to(ch, dir, OutputFormat::Rig, {true, 0.01});
  tinygltf::Model m;
  read_gltf_model(s.output, m);
  REQUIRE(m.scenes.size() >= 1);
  REQUIRE(m.scenes[0].nodes.size() == 1);
  const tinygltf::Node& root = m.nodes[size_t(m.scenes[0].nodes[0])];
  CHECK(root.name == "volskin_axes");
  REQUIRE(root.rotation.size() == 4);
  CHECK(root.rotation[0] == doctest::Approx(std::sqrt(0.5)));
  CHECK(root.rotation[3] == doctest::Approx(std::sqrt(0.5)));
  CHECK(root.scale == std::vector<double>{0.01, 0.01, 0.01});
  CHECK_FALSE(root.children.empty());
  for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    BakeOptions o;
    o.output_dir = test::scratch_dir("axes_bad");
    o.axes.scale = bad;
    CHECK_THROWS_WITH_AS(bake(ch, o), doctest::Contains("finite"), OptionError);
  }
}

TEST_CASE("point cache: volskin diff reads a pc2 or mdd folder, against OBJ frames and against itself") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string obj = test::scratch_dir("pc_diff_obj"), pc2 = test::scratch_dir("pc_diff_pc2"),
                    mdd = test::scratch_dir("pc_diff_mdd"), scaled = test::scratch_dir("pc_diff_scaled");
  bake_to(ch, obj, OutputFormat::Obj, {}, "3:6");
  bake_to(ch, pc2, OutputFormat::Pc2, {}, "3:6");
  bake_to(ch, mdd, OutputFormat::Mdd, {}, "3:6");
  bake_to(ch, scaled, OutputFormat::Pc2, {false, 2}, "3:6");
  const DiffResult same = diff_bakes(obj, pc2, DiffOptions{});
  CHECK(same.within_tolerance);
  CHECK(same.positions_compared);
  CHECK(same.b_kind.find("PC2") != std::string::npos);
  REQUIRE(same.frames.size() == 4);
  CHECK(same.frames.front().frame == 3);
  const DiffResult m = diff_bakes(pc2, mdd, DiffOptions{});
  CHECK(m.within_tolerance);
  REQUIRE(m.frames.size() == 4);
  CHECK(m.frames.front().frame == 3);  // MDD's indices from its volume.csv
  const DiffResult other = diff_bakes(pc2, scaled, DiffOptions{});
  CHECK_FALSE(other.within_tolerance);
}

TEST_CASE("point cache: a vertex no triangle uses is left out of the cache and of mesh.obj, the order kept") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 2, 3, p, t);
  // An unused vertex between the box's vertices 3 and 4: the others shift by one after it.
  p.insert(p.begin() + 12, {9, 9, 9});
  for (uint32_t& v : t)
    if (v >= 4) ++v;
  const Character ch = test::rigid_character(p, t);
  const std::string dir = test::scratch_dir("pc_unused");
  bake_to(ch, dir, OutputFormat::Pc2);
  const PointCache c = parse_point_cache(PointCacheKind::Pc2, read_file(dir + "/mesh.pc2"), "pc2");
  CHECK(c.points == 8);
  const ObjMesh mesh = read_obj(dir + "/mesh.obj");
  std::vector<double> used = p;
  used.erase(used.begin() + 12, used.begin() + 15);
  CHECK(mesh.positions == used);
  REQUIRE(c.frames.size() == 1);
  for (size_t i = 0; i < used.size(); ++i) CHECK(c.frames[0][i] == float(used[i]));
}

TEST_CASE("point cache: the CLI bakes --format pc2/mdd with --up/--scale and names --scale when it is bad") {
  const std::string in = "'" + test::testdata("elbow.gltf") + "'";
  const std::string dir = test::scratch_dir("pc_cli");
  std::string out;
  CHECK(test::run_cli("bake " + in + " -q --frames 0:2 --format mdd --up z --scale 100 -o '" + dir + "' --force",
                      &out) == 0);
  const PointCache c = parse_point_cache(PointCacheKind::Mdd, read_file(dir + "/mesh.mdd"), "mdd");
  CHECK(c.frames.size() == 3);
  CHECK(read_file(dir + "/mesh.obj").find("up z, scale 100\n") != std::string::npos);
  for (const char* bad : {"0", "-2", "nan", "inf"}) {
    CHECK(test::run_cli("bake " + in + " -q --scale " + bad + " -o '" + test::scratch_dir("pc_cli_bad") + "'", &out) ==
          2);
    CHECK(out.find("--scale") != std::string::npos);
  }
  CHECK(test::run_cli("bake " + in + " -q --up x -o '" + test::scratch_dir("pc_cli_bad") + "'", &out) != 0);
  CHECK(test::run_cli("plan " + in + " --format pc2 --chunk 5 -o '" + test::scratch_dir("pc_cli_plan") + "'", &out) ==
        2);
  CHECK(out.find("point cache") != std::string::npos);
}
