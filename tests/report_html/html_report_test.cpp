// The HTML report without a browser (scripts/ci/test_html_report.py drives one):
// what the page holds, its errors, where it is written. The page's parts:
// escaping, base64 as the browser decodes it, plots that hold the report.
#include <doctest/doctest.h>

#include <filesystem>
#include <regex>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "report_html/html_page.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "volskin/html_report.h"

using namespace volskin;
namespace fs = std::filesystem;

namespace {

std::string bake_elbow(const std::string& name, const std::string& args = "") {
  const std::string dir = test::scratch_dir(name);
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q --force -o \"" + dir + "\" " + args) == 0);
  return dir;
}

// The data-values of the plot series named `name`, as doubles (NaN for an empty field).
std::vector<double> series_values(const std::string& html, const std::string& name) {
  const std::regex re("data-name=\"" + name + "\" data-values=\"([^\"]*)\"");
  std::smatch m;
  REQUIRE(std::regex_search(html, m, re));
  std::vector<double> out;
  std::string field;
  for (char c : m[1].str() + " ") {
    if (c != ' ') { field += c; continue; }
    out.push_back(field.empty() ? NAN : std::stod(field));
    field.clear();
  }
  return out;
}

}  // namespace

TEST_CASE("html report: escaping and base64 as the browser's atob and Float32Array read them") {
  CHECK(html_escape("a<b>&\"c\"") == "a&lt;b&gt;&amp;&quot;c&quot;");
  const float one[2] = {1.0f, -2.0f};
  CHECK(base64_floats(one, 1) == "AACAPw==");  // 00 00 80 3f
  CHECK(base64_floats(one, 2) == "AACAPwAAAMA=");
  const uint32_t idx[1] = {0x01020304u};
  CHECK(base64_uint32(idx, 1) == "BAMCAQ==");
}

TEST_CASE("html report: the bake page's plot holds the report, plain LBS comes from the character") {
  const std::string dir = bake_elbow("html_bake", "--quality");
  const Character ch = load_character(test::testdata("elbow.gltf"));
  BakeReportInput in;
  in.bake_dir = dir;
  in.character = &ch;
  const std::string html = bake_report_html(in);
  const std::vector<FrameRow> rows = read_report(dir + "/volume.csv");
  const std::vector<double> corrected = series_values(html, "corrected"), base = series_values(html, "base skinning");
  const std::vector<double> plain = series_values(html, "plain LBS");
  REQUIRE(corrected.size() == rows.size());
  REQUIRE(plain.size() == rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    CHECK(corrected[i] == rows[i].corrected_drift);
    CHECK(base[i] == rows[i].skinned_drift);
    CHECK(plain[i] == rows[i].skinned_drift);  // LBS bake: the base is plain LBS, evaluated again alike
  }
  CHECK(std::abs(plain.back()) > 0.03);  // the bend loses volume under LBS
  // Offline: three.js inlined, nothing fetched; the worst frames linked; the input's summary.
  CHECK(html.find("Three.js Authors") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("<a href=\"#frame-") != std::string::npos);
  CHECK(html.find("1075 vertices") != std::string::npos);
  CHECK(html.find("\"frames\":[0,1,2,") != std::string::npos);
}

TEST_CASE("html report: without the character the page says why there is no plain LBS, and the viewer's frames are capped") {
  const std::string dir = bake_elbow("html_noinput");
  BakeReportInput in;
  in.bake_dir = dir;
  in.max_viewer_frames = 4;
  const std::string html = bake_report_html(in);
  CHECK(html.find("no plain LBS") != std::string::npos);
  CHECK(html.find("data-name=\"plain LBS\"") == std::string::npos);
  CHECK(html.find("\"frames\":[0,10,20,30]") != std::string::npos);
}

TEST_CASE("html report: a folder without a report is an InputError naming the file, and no page is left") {
  const std::string dir = test::scratch_dir("html_empty");
  BakeReportInput in;
  in.bake_dir = dir;
  CHECK_THROWS_WITH_AS(write_bake_report(dir + "/report.html", in), doctest::Contains("volume.csv"), InputError);
  CHECK(!fs::exists(dir + "/report.html"));
  std::string out;
  CHECK(test::run_cli("report \"" + dir + "\"", &out) == 2);
  CHECK(out.find("volume.csv") != std::string::npos);
}

TEST_CASE("html report: a page written into the bake folder is in its record, so bake --force removes it") {
  const std::string dir = bake_elbow("html_record");
  std::string out;
  REQUIRE(test::run_cli("report \"" + dir + "\" --input \"" + test::testdata("elbow.gltf") + "\"", &out) == 0);
  CHECK(out.find("report.html") != std::string::npos);
  const std::vector<std::string> files = recorded_files(dir);
  CHECK(std::find(files.begin(), files.end(), "report.html") != files.end());
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q --force --format none -o \"" + dir + "\"") == 0);
  CHECK(!fs::exists(dir + "/report.html"));
}

TEST_CASE("html report: bake --html writes the page with the options, warnings and timings") {
  const std::string dir = test::scratch_dir("html_bake_flag");
  const std::string page = test::scratch_path("html_bake_flag_page.html");
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -q --force -o \"" + dir + "\" --html \"" + page +
                        "\" --fps 10 --correction axis") == 0);
  const std::string html = read_file(page);
  CHECK(html.find("<th>--correction</th><td>axis</td>") != std::string::npos);
  CHECK(html.find("<th>--fps</th><td>10</td>") != std::string::npos);
  CHECK(html.find("id=\"timings\"") != std::string::npos);
  CHECK(html.find("Not recorded in the bake folder") == std::string::npos);
  std::string out;  // several bakes, one FILE: refused before baking
  CHECK(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" \"" + test::testdata("elbow.gltf") +
                          "\" -q -o \"" + test::scratch_dir("html_two") + "\" --html x.html", &out) == 2);
  CHECK(out.find("--html") != std::string::npos);
}

TEST_CASE("html report: the diff page shows the verdict, the worst frame and both shapes of it") {
  const std::string a = bake_elbow("html_diff_a"), b = bake_elbow("html_diff_b", "--correction none");
  const DiffResult r = diff_bakes(a, b, DiffOptions{});
  REQUIRE(!r.within_tolerance);
  const std::string html = diff_report_html(r, DiffOptions{}, a, b);
  CHECK(html.find("id=\"verdict\">DIFFERENT<") != std::string::npos);
  const std::string worst = std::to_string(r.frames[r.worst_frame].frame);
  CHECK(html.find("Worst frame: <a href=\"#frame-" + worst + "\">" + worst + "</a>") != std::string::npos);
  CHECK(html.find("\"overlay\":true") != std::string::npos);
  CHECK(html.find("\"frames\":[" + worst + "]") != std::string::npos);
  const std::string page = test::scratch_path("html_diff.html");
  CHECK(test::run_cli("diff \"" + a + "\" \"" + a + "\" --html \"" + page + "\"") == 0);
  CHECK(read_file(page).find("id=\"verdict\">within tolerance<") != std::string::npos);
}
