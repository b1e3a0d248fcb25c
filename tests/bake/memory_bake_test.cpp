// The in-memory bake (BakeOptions::in_memory, bake_to_memory): frames to a
// callback in frame order, the report as a value, no file written.
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

using namespace volskin;
namespace fs = std::filesystem;

namespace {

BakeOptions ten_frames(unsigned threads) {
  BakeOptions opt;
  opt.last_frame = 9;
  opt.threads = threads;
  return opt;
}

// The positions of each frame, by grid index, as a sink of one's own sees them.
class RecordingSink : public FrameSink {
public:
  explicit RecordingSink(std::map<size_t, std::vector<double>>& frames, size_t values) : frames_(frames), values_(values) {}
  SinkNeeds needs() const override { return {}; }
  void write(const FrameView& f, std::string&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_[f.index].assign(f.positions, f.positions + values_);
  }
  std::string output() const override { return ""; }

private:
  std::map<size_t, std::vector<double>>& frames_;
  size_t values_;
  std::mutex mutex_;
};

}  // namespace

TEST_CASE("an in-memory bake writes no file and its rows are the report a bake to disk writes") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const std::string dir = test::scratch_dir("memory_vs_disk");
  BakeOptions disk = ten_frames(2);
  disk.format = OutputFormat::None;
  disk.report_path = dir + "/volume.csv";
  const BakeSummary on_disk = bake(ch, disk);

  BakeOptions memory = ten_frames(2);
  memory.in_memory = true;
  memory.format = OutputFormat::None;
  const BakeSummary in_memory = bake(ch, memory);
  CHECK(in_memory.report_path.empty());
  CHECK(in_memory.output.empty());
  REQUIRE(in_memory.rows.size() == 10);
  CHECK(format_report(in_memory.rows) == format_report(on_disk.rows));
  CHECK(format_report(in_memory.rows) == read_file(disk.report_path));
  CHECK(in_memory.max_abs_drift < 1e-9);
  CHECK(in_memory.max_abs_skinned_drift > 1e-4);  // the bending elbow loses volume before the correction
}

TEST_CASE("bake_to_memory hands every frame to the callback once, in frame order, whatever the threads") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  std::map<size_t, std::vector<double>> recorded;
  BakeOptions own_sink = ten_frames(3);
  own_sink.in_memory = true;
  own_sink.make_sink = [&](const SinkSpec&) {
    return std::make_unique<RecordingSink>(recorded, ch.rest_positions.size());
  };
  const BakeSummary expected = bake(ch, own_sink);
  REQUIRE(recorded.size() == 10);

  for (unsigned threads : {1u, 4u}) {
    CAPTURE(threads);
    std::vector<size_t> order;
    std::vector<double> times;
    bool same_positions = true;
    const BakeSummary s = bake_to_memory(ch, ten_frames(threads), [&](const FrameView& f) {
      order.push_back(f.index);  // one call at a time: no lock needed
      times.push_back(f.time);
      CHECK(f.normals == nullptr);
      same_positions = same_positions && std::vector<double>(f.positions, f.positions + ch.rest_positions.size()) ==
                                             recorded.at(f.index);
    });
    CHECK(order == std::vector<size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    CHECK(same_positions);
    REQUIRE(s.rows.size() == 10);
    for (size_t k = 0; k < 10; ++k) CHECK(times[k] == s.rows[k].time);
    CHECK(format_report(s.rows) == format_report(expected.rows));
    CHECK(s.report_path.empty());
  }
}

TEST_CASE("what the bake_to_memory callback throws reaches the caller as it was thrown") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  struct Stop {
    size_t frame;
  };
  size_t calls = 0;
  try {
    bake_to_memory(ch, ten_frames(2), [&](const FrameView& f) {
      ++calls;
      if (f.index == 3) throw Stop{f.index};
    });
    FAIL("no exception");
  } catch (const Stop& stop) {
    CHECK(stop.frame == 3);
  }
  CHECK(calls == 4);
}

TEST_CASE("an in-memory bake refuses the options that name files") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeOptions opt = ten_frames(1);
  opt.in_memory = true;
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("format None"), OptionError);  // format Obj, no sink
  opt.format = OutputFormat::None;
  opt.output_dir = test::scratch_path("memory_refused");
  fs::remove_all(opt.output_dir);
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("no output folder"), OptionError);
  CHECK_FALSE(fs::exists(opt.output_dir));
  opt.output_dir.clear();
  opt.report_path = test::scratch_path("memory_refused.csv");
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("no report file"), OptionError);
  CHECK_THROWS_WITH_AS(bake_to_memory(ch, opt, {}), doctest::Contains("no report file"), OptionError);
  opt.report_path.clear();
  opt.last_frame = SIZE_MAX;
  opt.frames = {1, 3};
  CHECK_THROWS_WITH_AS(bake(ch, opt), doctest::Contains("not a list"), OptionError);
  opt.frames.clear();
  CHECK(bake(ch, opt).rows.size() > 10);  // the whole clip, nowhere but in memory
}
