// The exact volume of the bake: the fast exact path on every frame, CGAL (the
// oracle) re-checking the first, last and worst frames, or CGAL everywhere;
// the report's exact_method column, old reports without it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "volskin/report.h"

using namespace volskin;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

BakeSummary bake_report(const Character& ch, const std::string& name, ExactCheck check, OutputFormat format,
                        CorrectionMethod method) {
  BakeOptions opt;
  opt.format = format;
  if (format == OutputFormat::None) opt.report_path = test::scratch_dir(name) + "/volume.csv";
  else opt.output_dir = test::scratch_dir(name);
  opt.component_report_path = test::scratch_path(name) + "/components.csv";
  opt.exact_check = check;
  opt.correction.method = method;
  opt.threads = 2;
  return bake(ch, opt);
}

}  // namespace

TEST_CASE("exact check: the fast exact volume is CGAL's, bit for bit, on every frame of the bundled characters") {
  struct Case {
    const char* file;
    OutputFormat format;
    CorrectionMethod method;
  };
  const Case cases[] = {{"elbow.gltf", OutputFormat::None, CorrectionMethod::None},
                        {"elbow.gltf", OutputFormat::Glb, CorrectionMethod::Axis},  // float32 positions
                        {"twist.glb", OutputFormat::None, CorrectionMethod::Axis},
                        {"creature.gltf", OutputFormat::None, CorrectionMethod::Normal},
                        {"features/two_skins.gltf", OutputFormat::None, CorrectionMethod::Axis}};
  for (const Case& c : cases) {
    CAPTURE(c.file);
    CAPTURE(int(c.format));
    const Character ch = load_character(test::testdata(c.file));
    const BakeSummary fast = bake_report(ch, "exact_fast", ExactCheck::Fast, c.format, c.method);
    const std::string fast_components = read_file(test::scratch_path("exact_fast") + "/components.csv");
    const BakeSummary cgal = bake_report(ch, "exact_cgal", ExactCheck::Cgal, c.format, c.method);
    const std::string cgal_components = read_file(test::scratch_path("exact_cgal") + "/components.csv");
    REQUIRE(fast.rows.size() == cgal.rows.size());
    REQUIRE(fast.rows.size() > 1);
    // Every frame and component: the same doubles (the per-component exact
    // volumes are in the component report, which has no method column).
    CHECK(fast_components == cgal_components);
    size_t worst = 0;
    for (size_t k = 0; k < fast.rows.size(); ++k) {
      CHECK(std::isfinite(fast.rows[k].exact_volume));
      CHECK(same_bits(fast.rows[k].exact_volume, cgal.rows[k].exact_volume));
      CHECK(same_bits(fast.rows[k].exact_drift, cgal.rows[k].exact_drift));
      CHECK(cgal.rows[k].exact_method == ExactMethod::Cgal);
      if (std::abs(fast.rows[k].exact_drift) > std::abs(fast.rows[worst].exact_drift)) worst = k;
    }
    // CGAL re-checked the first, the last and the worst frame, and only those.
    std::vector<size_t> want = {0, fast.rows.size() - 1, worst};
    std::sort(want.begin(), want.end());
    want.erase(std::unique(want.begin(), want.end()), want.end());
    CHECK(fast.cgal_checked_frames == want);
    CHECK(cgal.cgal_checked_frames.empty());
    for (size_t k = 0; k < fast.rows.size(); ++k) {
      const bool checked = std::find(want.begin(), want.end(), k) != want.end();
      CHECK(fast.rows[k].exact_method == (checked ? ExactMethod::FastCgal : ExactMethod::Fast));
    }
    CHECK(fast.exact_seconds > 0);
    CHECK(fast.exact_seconds <= fast.seconds);
    CHECK(fast.cgal_check_seconds > 0);
    CHECK(fast.cgal_check_seconds <= fast.exact_seconds);
    CHECK(cgal.cgal_check_seconds == 0);
  }
}

TEST_CASE("exact check: off computes nothing and says so in every row") {
  const Character ch = load_character(test::testdata("elbow.gltf"));
  const BakeSummary off = bake_report(ch, "exact_off", ExactCheck::Off, OutputFormat::None, CorrectionMethod::Axis);
  for (const FrameRow& r : off.rows) {
    CHECK(std::isnan(r.exact_volume));
    CHECK(r.exact_method == ExactMethod::None);
  }
  CHECK(off.cgal_checked_frames.empty());
  CHECK(off.exact_seconds == 0);
  // The column round-trips through the file.
  const auto back = read_report(test::scratch_path("exact_off") + "/volume.csv");
  REQUIRE(back.size() == off.rows.size());
  for (const FrameRow& r : back) CHECK(r.exact_method == ExactMethod::None);
}

TEST_CASE("report: exact_method round-trips, and reports without the column still read") {
  std::vector<FrameRow> rows(4);
  const ExactMethod methods[] = {ExactMethod::None, ExactMethod::Fast, ExactMethod::FastCgal, ExactMethod::Cgal};
  for (size_t k = 0; k < rows.size(); ++k) {
    rows[k].frame = k;
    rows[k].exact_method = methods[k];
    rows[k].exact_volume = k ? 0.5 + double(k) : NAN;
  }
  const std::string dir = test::scratch_dir("report_columns");
  write_file_atomic(dir + "/new.csv", format_report(rows));
  const auto back = read_report(dir + "/new.csv");
  REQUIRE(back.size() == rows.size());
  for (size_t k = 0; k < rows.size(); ++k) CHECK(back[k].exact_method == methods[k]);
  CHECK(std::string(report_header()).find(",rms_displacement,exact_method") != std::string::npos);

  // A report of a volskin before the column: 12 fields; its exact volumes were CGAL's.
  const std::string old_header =
      "frame,time,rest_volume,target_volume,skinned_volume,corrected_volume,skinned_drift,corrected_drift,"
      "exact_volume,exact_drift,max_displacement,rms_displacement\n";
  std::ofstream(dir + "/old.csv") << old_header << "0,0,1,1,1,1,0,0,1,0,0,0\n1,0.5,1,1,1,1,0,0,,,0,0\n";
  const auto old = read_report(dir + "/old.csv");
  REQUIRE(old.size() == 2);
  CHECK(old[0].exact_method == ExactMethod::Cgal);
  CHECK(old[0].exact_volume == 1);
  CHECK(old[1].exact_method == ExactMethod::None);

  // Mixed or unknown: refused, naming the line.
  std::ofstream(dir + "/extra.csv") << old_header << "0,0,1,1,1,1,0,0,1,0,0,0,fast\n";
  CHECK_THROWS_AS(read_report(dir + "/extra.csv"), InputError);
  std::ofstream(dir + "/missing.csv") << report_header() << "\n0,0,1,1,1,1,0,0,1,0,0,0\n";
  CHECK_THROWS_WITH_AS(read_report(dir + "/missing.csv"), doctest::Contains("line 2"), InputError);
  std::ofstream(dir + "/unknown.csv") << report_header() << "\n0,0,1,1,1,1,0,0,1,0,0,0,exactish\n";
  CHECK_THROWS_WITH_AS(read_report(dir + "/unknown.csv"), doctest::Contains("exact_method"), InputError);
}
