// The bake's second hardening round (issue 12): frames whose numbers would
// overflow are bad input, work limits refuse before anything is written, the
// output folder is locked, a failed bake leaves a prefix, and the summary
// knows when no drift is defined.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "output/glb_sequence.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

Character unit_box() {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  return test::rigid_character(p, t);
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

BakeOptions obj_into(const std::string& dir) {
  BakeOptions opt;
  opt.output_dir = dir;
  opt.threads = 1;
  return opt;
}

}  // namespace

TEST_CASE("a joint transform beyond 1e60 is bad input naming the node and frame, and nothing is left") {
  // Scale keys 1 -> s over 1 s: frame 0 is fine, frame 1 (t = 1/30 s) is not.
  for (const double s : {1e154, 1e300}) {
    CAPTURE(s);
    Character ch = unit_box();
    test::add_joint_clip(ch, ChannelPath::Scale, {0, 1}, {1, 1, 1, s, s, s});
    const std::string dir = test::scratch_dir("overflow_scale");
    std::string message;
    try {
      bake(ch, obj_into(dir));
    } catch (const InputError& e) {
      message = e.what();
    }
    CAPTURE(message);
    CHECK(message.find("nodes[0] 'joint'") != std::string::npos);
    CHECK(message.find("frame 1") != std::string::npos);
    CHECK(message.find("global transform") != std::string::npos);
    CHECK(names_in(dir).empty());  // frame 0 was written, then removed; no lock file, no report
  }
}

TEST_CASE("a coordinate beyond float32 is bad input for a float32 output, not 'inf' in the file") {
  Character ch = unit_box();
  test::add_joint_clip(ch, ChannelPath::Translation, {0, 1}, {0, 0, 0, 1e39, 0, 0});
  const Topology topo = build_topology(ch);
  EvaluatorOptions eo;
  eo.oracle = true;
  eo.quantize = [&](double* p) { round_to_float32(p, size_t(ch.vertex_count()) * 3, p); };
  FrameEvaluator eval(ch, topo, nullptr, eo);
  FrameRow row;
  eval.evaluate(&ch.clips[0], 0.0, row);
  CHECK(row.exact_volume == 1.0);
  CHECK_THROWS_WITH_AS(eval.evaluate(&ch.clips[0], 1.0, row), doctest::Contains("float32"), InputError);
  // In doubles (OBJ) the same frame is fine and CGAL measures it (the unit box
  // at 1e39 collapses in double precision, but nothing overflows).
  FrameEvaluator doubles(ch, topo, nullptr, {.oracle = true});
  CHECK_NOTHROW(doubles.evaluate(&ch.clips[0], 1.0, row));
  CHECK(std::isfinite(row.exact_volume));
}

TEST_CASE("the summary says whether any drift was defined") {
  std::vector<double> p;
  std::vector<uint32_t> t;
  test::box(0, 0, 0, 1, 1, 1, p, t);
  t.resize(t.size() - 3);  // one triangle less: open
  const Character open = test::rigid_character(p, t);
  BakeOptions opt = obj_into(test::scratch_dir("drift_undefined"));
  opt.format = OutputFormat::None;
  opt.close_holes = false;  // capped, the box would be closed
  const BakeSummary s = bake(open, opt);
  CHECK_FALSE(s.drift_defined);
  CHECK(std::isnan(s.rows[0].skinned_drift));
  opt.output_dir = test::scratch_dir("drift_defined");
  CHECK(bake(unit_box(), opt).drift_defined);
}

TEST_CASE("work limits refuse the bake before the output folder is touched, naming the option") {
  Character ch = unit_box();
  test::add_joint_clip(ch, ChannelPath::Translation, {0, 1}, {0, 0, 0, 1, 0, 0});  // 31 frames of 8 vertices
  const std::string dir = test::scratch_path("limits_untouched");
  fs::remove_all(dir);
  struct Case {
    const char* option;
    void (*set)(BakeOptions&);
  };
  const Case cases[] = {
      {"max_frames", [](BakeOptions& o) { o.max_frames = 30; }},
      {"max_vertex_frames", [](BakeOptions& o) { o.max_vertex_frames = 31 * 8 - 1; }},
      {"max_output_bytes", [](BakeOptions& o) { o.max_output_bytes = 1000; }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.option);
    BakeOptions opt = obj_into(dir);
    c.set(opt);
    try {
      bake(ch, opt);
      FAIL("no LimitError");
    } catch (const LimitError& e) {
      CHECK(e.option() == c.option);
      CHECK(std::string(e.what()).rfind("inline", 0) == 0);
    }
    CHECK_FALSE(fs::exists(dir));
  }
  BakeOptions opt = obj_into(dir);
  opt.max_frames = 31;
  opt.max_vertex_frames = 31 * 8;
  CHECK(bake(ch, opt).frames == 31);
}

TEST_CASE("a mesh instanced by many skinned nodes is refused beyond max_instancing") {
  // 8,193 nodes sharing an 8-vertex mesh: 65,544 vertices, past the floor
  // below which any instancing is allowed, 8,193 times what the file holds.
  nlohmann::json doc = nlohmann::json::parse(read_file(test::testdata("features/interp_linear.gltf")));
  for (int i = 0; i < 8192; ++i) {
    doc["nodes"].push_back(doc["nodes"][0]);
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size() - 1);
  }
  // Refused by the load, from the counts, before an instance is built.
  CHECK_THROWS_WITH_AS(load_character_from_memory(doc.dump(), "crowd.gltf"), doctest::Contains("8193 times over"),
                       LimitError);
  const Character ch = load_character_from_memory(doc.dump(), "crowd.gltf", {uint64_t(1) << 24, 8193});
  CHECK(ch.vertex_count() == 8193 * 8);
  CHECK(ch.file_vertex_count == 8);
  BakeOptions opt;
  opt.output_dir = test::scratch_dir("instancing");
  opt.format = OutputFormat::None;
  opt.exact_check = ExactCheck::Off;
  opt.fps = 2;
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("8193 times over"), LimitError);  // and by the bake
  opt.max_instancing = 8193;
  CHECK(bake(ch, opt).frames > 1);
}

TEST_CASE("a bake into a folder another volskin is writing is refused, and --force deletes none of its files") {
  const std::string dir = test::scratch_dir("locked");
  {
    const OutputDirLock other(dir);
    const std::string theirs = dir + "/.frame_0003.obj.tmp4242";
    write_file_atomic(theirs, "half a frame");
    for (const bool force : {false, true}) {
      BakeOptions opt = obj_into(dir);
      opt.force = force;
      const std::string expected = "is being written by another volskin (pid " + std::to_string(::getpid()) + ")";
      CHECK_THROWS_WITH_AS(bake(unit_box(), opt), doctest::Contains(expected.c_str()), OutputError);
      CHECK(fs::exists(theirs));
    }
    fs::remove(theirs);
  }
  // Released: the lock file is gone, and the folder counts as empty again.
  CHECK(names_in(dir).empty());
  CHECK(bake(unit_box(), obj_into(dir)).frames == 1);
  CHECK(names_in(dir) == std::vector<std::string>{".volskin-bake.json", "frame_0000.obj", "volume.csv"});
}

TEST_CASE("a lock file left by a crashed bake takes nothing: the folder is empty and the next bake takes it over") {
  const std::string dir = test::scratch_dir("stale_lock");
  write_file_atomic(dir + "/" + kLockFileName, "12345");
  CHECK(bake(unit_box(), obj_into(dir)).frames == 1);
  CHECK(names_in(dir) == std::vector<std::string>{".volskin-bake.json", "frame_0000.obj", "volume.csv"});
}

TEST_CASE("FrameSink::discard_from leaves frames 0..k-1") {
  const Character ch = unit_box();
  const std::string dir = test::scratch_dir("discard");
  const std::vector<double> times = {0, 1, 2, 3, 4, 5};
  auto sink = make_frame_sink({OutputFormat::Obj, dir, &ch, times, -1, MorphStorage::Sparse});
  std::vector<double> normals(ch.rest_positions.size(), 0.0);
  std::string scratch;
  for (size_t k : {0, 1, 2, 4, 5})  // frame 3 "failed"
    sink->write({k, times[k], ch.rest_positions.data(), normals.data(), nullptr}, scratch);
  sink->discard_from(3);
  CHECK(names_in(dir) == std::vector<std::string>{"frame_0000.obj", "frame_0001.obj", "frame_0002.obj"});
  sink->discard_from(0);
  CHECK(names_in(dir).empty());
}

TEST_CASE("a bake cancelled before it starts writes nothing") {
  const std::string dir = test::scratch_path("cancelled_early");
  fs::remove_all(dir);
  std::atomic<bool> cancel{true};
  BakeOptions opt = obj_into(dir);
  opt.cancel = &cancel;
  CHECK_THROWS_AS(bake(unit_box(), opt), Interrupted);
  CHECK_FALSE(fs::exists(dir));
}
