// The farm's library parts: frame specs, runs, the manifest read back, and the
// exact_method marks of joined chunks.
#include <doctest/doctest.h>

#include <filesystem>

#include "bake/frame_selection.h"
#include "core/file_util.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/farm.h"

namespace fs = std::filesystem;
using namespace volskin;

TEST_CASE("farm: frame specs as farms write them") {
  CHECK(parse_frame_spec("1-10") == std::vector<size_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  CHECK(parse_frame_spec("1-3,5,7-20:4") == std::vector<size_t>{1, 2, 3, 5, 7, 11, 15, 19});
  CHECK(parse_frame_spec("5,1-2,2") == std::vector<size_t>{1, 2, 5});  // sorted, each once
  CHECK(parse_frame_spec("0-0") == std::vector<size_t>{0});
  for (const char* bad : {"", "1-", "-3", "1-3,", "a", "1-3:0", "5-2", "1--3", "3:2", "1-3:x", "2-1:1", "0-2000000000"})
    CHECK_THROWS_AS(parse_frame_spec(bad), OptionError);
  try {
    parse_frame_spec("1-3,7-x");
    FAIL("accepted");
  } catch (const OptionError& e) {
    CHECK(e.option() == "frames");
    CHECK(std::string(e.problem()).find("'7-x'") != std::string::npos);
  }
}

TEST_CASE("farm: runs and chunk names") {
  const std::vector<FrameRun> r = frame_runs({1, 2, 3, 5, 7, 8});
  REQUIRE(r.size() == 3);
  CHECK((r[0].first == 1 && r[0].last == 3 && r[1].first == 5 && r[1].last == 5 && r[2].first == 7 && r[2].last == 8));
  CHECK(chunk_folder_name({7, 13}) == "0007-0013");
  CHECK(chunk_folder_name({9999, 12000}) == "9999-12000");
}

TEST_CASE("farm: joined chunks keep fast+cgal only where a one-machine bake has CGAL check") {
  // Two chunks 0-2 and 3-5, each with its own first, last and worst checked.
  std::vector<FrameRow> rows(6);
  const double drift[] = {1e-15, 3e-15, 2e-15, 1e-15, 5e-15, 1e-15};
  for (size_t k = 0; k < 6; ++k) {
    rows[k].frame = k;
    rows[k].exact_volume = 1;
    rows[k].exact_drift = drift[k];
    rows[k].exact_method = ExactMethod::Fast;
  }
  for (size_t k : {0, 1, 2, 3, 4, 5}) rows[k].exact_method = ExactMethod::FastCgal;  // both chunks' ends and worsts
  const std::vector<size_t> kept = keep_whole_bake_checks(rows);
  CHECK(kept == std::vector<size_t>{0, 4, 5});  // the first, the worst, the last of the whole
  CHECK(rows[1].exact_method == ExactMethod::Fast);
  CHECK(rows[4].exact_method == ExactMethod::FastCgal);
  // A frame the whole would check but whose chunk did not is not marked checked.
  rows[4].exact_method = ExactMethod::Fast;
  CHECK(keep_whole_bake_checks(rows) == std::vector<size_t>{0, 5});
}

TEST_CASE("farm: a manifest is read back as written, a bad line is named") {
  const std::string dir = test::scratch_dir("farm_manifest");
  FarmPlan plan{dir + "/plan.jsonl", {"--fps", "24"}, "obj", {}};
  plan.tasks.push_back({0, "/in/a.gltf", "walk", 0, 9, dir + "/a"});
  plan.tasks.push_back({1, "/in/a.gltf", "walk", 10, 12, dir + "/a"});
  write_manifest(plan, false);
  CHECK_THROWS_AS(write_manifest(plan, false), OutputError);  // a plan is there
  const FarmPlan back = read_manifest(dir);
  CHECK(back.bake_args == plan.bake_args);
  REQUIRE(back.tasks.size() == 2);
  CHECK(back.tasks[1].first == 10);
  CHECK(back.tasks[1].last == 12);
  CHECK(back.tasks[1].animation == "walk");
  CHECK(back.tasks[1].folder == fs::path(dir + "/a").lexically_normal().string());
  CHECK(back.tasks[1].chunk() == (fs::path(back.tasks[1].folder) / "chunks" / "0010-0012").string());

  const std::string text = read_file(plan.manifest);
  auto refused = [&](const std::string& changed, const std::string& line, const std::string& what) {
    write_file_atomic(dir + "/bad.jsonl", changed);
    try {
      read_manifest(dir + "/bad.jsonl");
      FAIL("accepted: " << changed);
    } catch (const InputError& e) {
      CHECK(e.file() == dir + "/bad.jsonl");
      CHECK(e.field() == line);
      CHECK_MESSAGE(e.problem().find(what) != std::string::npos, e.problem());
    }
  };
  const size_t second = text.find('\n') + 1, third = text.find('\n', second) + 1;
  refused(text.substr(0, third) + "not json\n", "line 3", "not a JSON object");
  refused(text.substr(0, third), "line 2", "declares 2 tasks, the file holds 1");
  refused(text + text.substr(second, third - second), "line 4", "more tasks than the 2");
  std::string swapped = text;
  swapped.replace(swapped.find("\"first\":10"), 10, "\"first\":13");
  refused(swapped, "line 3", "'first' is after 'last'");
  std::string renumbered = text;
  renumbered.replace(renumbered.find("\"task\":1"), 8, "\"task\":5");
  refused(renumbered, "line 3", "task 5 where task 1 belongs");
  std::string no_input = text;
  no_input.replace(no_input.find("\"input\""), 7, "\"inptu\"");
  refused(no_input, "line 2", "'input' is missing");
  refused("{\"tasks\":0}\n", "line 1", "not a volskin plan");
}
