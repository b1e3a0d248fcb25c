// End-to-end: run the built CLI, read its OBJ frames and CSV back, check them
// against the library and against CGAL on the coordinates as read back.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_support.h"
#include "core/file_util.h"
#include "mesh/exact_volume.h"
#include "volskin/gltf.h"
#include "output/obj_reader.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {
std::string frame_path(const std::string& dir, size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame_%04zu.obj", k);
  return dir + name;
}

// Bakes `input` with the CLI and checks every written frame against the report
// and CGAL. Returns the report rows.
std::vector<FrameRow> bake_and_check(const std::string& input, const std::string& dir, const std::string& extra = "") {
  std::string out;
  const int code = test::run_cli("bake \"" + input + "\" -o \"" + dir + "\" -q " + extra, &out);
  INFO(out);
  REQUIRE(code == 0);
  const Character ch = load_character(input);
  const Topology topo = build_topology(ch);
  const std::vector<FrameRow> rows = read_report(dir + "/volume.csv");
  REQUIRE(!rows.empty());
  ExactVolume oracle(topo);
  std::vector<double> welded(size_t(topo.welded_count()) * 3), per(topo.closed_components.size());
  for (const FrameRow& r : rows) {
    const ObjMesh obj = read_obj(frame_path(dir, r.frame));
    REQUIRE(obj.positions.size() == size_t(ch.vertex_count()) * 3);
    REQUIRE(obj.normals.size() == obj.positions.size());
    CHECK(obj.triangles == ch.triangles);
    gather_welded(topo, obj.positions.data(), welded.data());
    if (topo.closed_components.empty()) continue;
    // CGAL on the coordinates read back from the file: the same doubles.
    const double exact = oracle.compute(welded.data(), per.data());
    CHECK(exact == r.exact_volume);
    CHECK(std::abs(r.corrected_volume / exact - 1) < 1e-9);
    CHECK(r.exact_drift == doctest::Approx(exact / r.target_volume - 1).epsilon(1e-12));
  }
  return rows;
}
}  // namespace

TEST_CASE("CLI bake of the bundled elbow: frames and report read back and agree with CGAL") {
  const std::string dir = test::scratch_dir("cli_elbow");
  const auto rows = bake_and_check(test::testdata("elbow.gltf"), dir, "--correction none --skinning lbs");
  CHECK(rows.size() == 31);  // 1 s at 30 fps
  CHECK(std::abs(rows.front().skinned_drift) < 1e-12);
  // The collapsing elbow: bent to 120 deg, LBS loses 4.1 % (testdata/README.md).
  CHECK(rows.back().exact_drift == doctest::Approx(0.372177151 / 0.388228568 - 1).epsilon(1e-5));
  for (const auto& r : rows) CHECK(r.corrected_volume == r.skinned_volume);
  // UVs are written for every vertex of the elbow.
  const ObjMesh obj = read_obj(frame_path(dir, 0));
  CHECK(obj.uvs.size() / 2 == obj.positions.size() / 3);
}

TEST_CASE("CLI bake of the Khronos characters reads back exactly") {
  if (!test::shared_assets_available("CLI bake of Khronos characters")) return;
  bake_and_check(test::asset("RiggedSimple/glTF/RiggedSimple.gltf"), test::scratch_dir("cli_rs"));
  bake_and_check(test::asset("Fox/glTF-Binary/Fox.glb"), test::scratch_dir("cli_fox"), "--animation Walk");
  bake_and_check(test::asset("SimpleSkin/glTF/SimpleSkin.gltf"), test::scratch_dir("cli_ss"), "--fps 5");
}

TEST_CASE("CLI: --oracle off leaves the exact columns empty, --format none writes no frames") {
  const std::string dir = test::scratch_dir("cli_fast");
  std::string summary;
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --oracle off --format none",
                        &summary) == 0);
  CHECK(summary.find("exact") == std::string::npos);
  const auto rows = read_report(dir + "/volume.csv");
  REQUIRE(rows.size() == 31);
  for (const auto& r : rows) CHECK(std::isnan(r.exact_volume));
  for (const auto& r : rows) CHECK(r.exact_method == ExactMethod::None);
  CHECK_FALSE(fs::exists(frame_path(dir, 0)));
  std::ifstream csv(dir + "/volume.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header == report_header());
}

TEST_CASE("CLI: --oracle fast (the default, also 'on'), cgal and off, and the exact_method column") {
  std::vector<std::vector<FrameRow>> reports;
  for (const char* mode : {"", "--oracle on", "--oracle fast", "--oracle cgal"}) {
    CAPTURE(mode);
    const std::string dir = test::scratch_dir("cli_oracle");
    std::string out;
    REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --format none " + mode, &out) == 0);
    const bool cgal = std::string(mode) == "--oracle cgal";
    CHECK(out.find(cgal ? "by CGAL" : "CGAL agrees on frames 0, 30") != std::string::npos);
    // CGAL's check of 2 or 3 frames costs ~1,000 fast frames: far more than 20 % of
    // this 31-frame bake, so the summary says how long it took.
    if (!cgal) CHECK(out.find("the exact check took") != std::string::npos);
    if (!cgal) CHECK(out.find("CGAL's check of") != std::string::npos);
    reports.push_back(read_report(dir + "/volume.csv"));
    REQUIRE(reports.back().size() == 31);
    // Fast: frames 0 and 30 checked by CGAL, and the worst one (wherever it is).
    size_t checked = 0;
    for (const FrameRow& r : reports.back()) {
      if (cgal) CHECK(r.exact_method == ExactMethod::Cgal);
      else if (r.frame == 0 || r.frame == 30) CHECK(r.exact_method == ExactMethod::FastCgal);
      else CHECK((r.exact_method == ExactMethod::Fast || r.exact_method == ExactMethod::FastCgal));
      checked += r.exact_method == ExactMethod::FastCgal;
    }
    CHECK(checked <= (cgal ? 0u : 3u));
  }
  for (size_t m = 1; m < reports.size(); ++m)
    for (size_t k = 0; k < reports[0].size(); ++k) CHECK(reports[m][k].exact_volume == reports[0][k].exact_volume);
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + test::scratch_dir("cli_oracle_bad") +
                          "\" --oracle sometimes", &out) == 2);
}

TEST_CASE("CLI: refuses a non-empty output folder unless --force") {
  const std::string dir = test::scratch_dir("cli_force");
  std::ofstream(dir + "/keep.txt") << "user file\n";
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" -q", &out) == 2);
  CHECK(out.find("not empty") != std::string::npos);
  CHECK_FALSE(fs::exists(frame_path(dir, 0)));
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" -q --force") == 0);
  CHECK(fs::exists(frame_path(dir, 30)));
  CHECK(fs::exists(dir + "/keep.txt"));
  // A re-bake at a lower rate leaves no stale frames behind.
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" -q --force --fps 10") == 0);
  CHECK(fs::exists(frame_path(dir, 10)));
  CHECK_FALSE(fs::exists(frame_path(dir, 11)));
}

TEST_CASE("CLI: usage and input errors exit 2 with a message naming the problem") {
  std::string out;
  CHECK(test::run_cli("bake /nonexistent/char.gltf -o /tmp/x", &out) == 2);
  CHECK(out.find("/nonexistent/char.gltf") != std::string::npos);
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + test::scratch_dir("cli_anim") +
                          "\" --animation nosuch",
                      &out) == 2);
  CHECK(out.find("nosuch") != std::string::npos);
  CHECK(out.find("bend") != std::string::npos);  // lists what exists
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + test::scratch_dir("cli_fps") + "\" --fps -3", &out) == 2);
  CHECK(out.find("--fps") != std::string::npos);
  CHECK(test::run_cli("frobnicate", &out) == 2);
  CHECK(test::run_cli("--help", &out) == 0);
  CHECK(out.find("bake") != std::string::npos);
}

TEST_CASE("CLI info describes components and exact rest volume") {
  std::string out;
  REQUIRE(test::run_cli("info \"" + test::testdata("elbow.gltf") + "\"", &out) == 0);
  CHECK(out.find("closed, rest volume") != std::string::npos);
  CHECK(out.find("(exact)") != std::string::npos);
  CHECK(out.find("animation 0 'bend'") != std::string::npos);
}

TEST_CASE("CLI: --cor-sigma and --cor-subdivision reach the CoR skinning, and bad values name the flag") {
  const std::string dir = test::scratch_dir("cli_cor_flags");
  auto skinned_loss = [&](const std::string& flags) {
    REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force -q --format none "
                          "--correction none --skinning cor " + flags) == 0);
    return read_report(dir + "/volume.csv").back().skinned_drift;
  };
  const double base = skinned_loss("");
  CHECK(skinned_loss("--cor-slide on") == base);  // the default
  // On the elbow's tube the slid centres hardly depend on sigma: compare the paper's.
  const double paper = skinned_loss("--cor-slide off");
  CHECK(paper != base);
  CHECK(skinned_loss("--cor-slide off --cor-sigma 0.1 --cor-subdivision 0.1") == paper);  // the defaults
  CHECK(skinned_loss("--cor-slide off --cor-sigma 0.3") != paper);
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force --skinning cor --cor-sigma -1", &out) == 2);
  CHECK(out.find("--cor-sigma") != std::string::npos);
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -o \"" + dir + "\" --force --skinning cor --cor-subdivision 0", &out) == 2);
  CHECK(out.find("--cor-subdivision") != std::string::npos);
}

TEST_CASE("CLI: --bend and --creases reach the smooth correction, and bad values are refused") {
  const std::string dir = test::scratch_dir("cli_bend_creases");
  auto corrected = [&](const std::string& flags) {
    REQUIRE(test::run_cli("bake \"" + test::testdata("arm.glb") + "\" -o \"" + dir + "\" --force -q --format none " +
                          flags) == 0);
    return volskin::read_file(dir + "/volume.csv");
  };
  const std::string base = corrected("");
  CHECK(corrected("--bend off --creases spare") == base);  // the defaults
  CHECK(corrected("--bend on") != base);
  CHECK(corrected("--creases off") != base);
  std::string out;
  CHECK(test::run_cli("bake \"" + test::testdata("arm.glb") + "\" -o \"" + dir + "\" --force --bend maybe", &out) == 2);
  CHECK(out.find("--bend") != std::string::npos);
}
