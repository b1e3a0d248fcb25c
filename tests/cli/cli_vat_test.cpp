// End to end: `volskin bake --format vat` and its flags, their exit codes and
// messages, and `volskin diff` / `bake --check` on VAT folders.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "formats/vat/exr_read.h"
#include "test_support.h"
#include "volskin/diff.h"
#include "volskin/report.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string elbow() { return "\"" + test::testdata("elbow.gltf") + "\""; }

int bake(const std::string& dir, const std::string& args, std::string* out = nullptr) {
  return test::run_cli("bake " + elbow() + " -o \"" + dir + "\" --force " + args, out);
}

}  // namespace

TEST_CASE("CLI --format vat writes the four files, and the vat flags set what vat.json and the textures say") {
  const std::string dir = test::scratch_dir("cli_vat");
  std::string out;
  REQUIRE(bake(dir, "--format vat", &out) == 0);
  CHECK(out.find("frames in " + dir) != std::string::npos);
  for (const char* f : {"positions.exr", "normals.exr", "mesh.glb", "vat.json", "volume.csv"})
    CHECK_MESSAGE(fs::exists(dir + "/" + f), f);
  json d = json::parse(volskin::read_file(dir + "/vat.json"));
  CHECK(d["encoding"] == "offset");
  CHECK(d["precision"] == "half");
  CHECK(d["frame_count"] == 31);
  CHECK(d["width"] == 1075);
  CHECK(volskin::read_exr_info(dir + "/positions.exr").half);

  REQUIRE(bake(dir, "-q --format vat --vat-encoding absolute --vat-precision float --vat-normals none "
                    "--vat-max-width 300 --vat-power-of-two") == 0);
  CHECK_FALSE(fs::exists(dir + "/normals.exr"));
  d = json::parse(volskin::read_file(dir + "/vat.json"));
  CHECK(d["encoding"] == "absolute");
  CHECK(d["precision"] == "float");
  CHECK(d["files"]["normals"].is_null());
  CHECK(d["width"] == 256);
  CHECK(d["height"] == 256);  // 31 frames of 5 rows = 155
  const volskin::ExrInfo info = volskin::read_exr_info(dir + "/positions.exr");
  CHECK(info.float32);
  CHECK(info.width == 256);
}

TEST_CASE("CLI --format vat: bad vat flags exit 2 naming the flag, and a tall texture is a warning, not an error") {
  const std::string dir = test::scratch_dir("cli_vat_bad");
  std::string out;
  CHECK(bake(dir, "--format vat --vat-max-width 0", &out) == 2);
  CHECK(out.find("--vat-max-width") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/vat.json"));
  CHECK(bake(dir, "--format vat --vat-max-width -5", &out) == 2);
  CHECK(bake(dir, "--format vat --vat-encoding relative", &out) == 2);
  CHECK(out.find("--vat-encoding") != std::string::npos);
  CHECK(bake(dir, "--format vat --vat-precision double", &out) == 2);
  CHECK(out.find("--vat-precision") != std::string::npos);
  CHECK(bake(dir, "--format vat --vat-normals off", &out) == 2);

  CHECK(bake(dir, "--format vat --vat-max-width 16 --fps 150 --oracle off", &out) == 0);
  CHECK(out.find("warning: the vertex animation texture is 16 x 10268") != std::string::npos);
  CHECK(out.find("120 of the 151 frames fit") != std::string::npos);
}

TEST_CASE("CLI diff: two VAT bakes agree, and VAT vs OBJ agrees within the tolerance vat.json documents") {
  const std::string a = test::scratch_dir("cli_vat_diff_a"), b = test::scratch_dir("cli_vat_diff_b");
  const std::string obj = test::scratch_dir("cli_vat_diff_obj");
  REQUIRE(bake(a, "-q --format vat") == 0);
  REQUIRE(bake(b, "-q --format vat --threads 2") == 0);
  REQUIRE(bake(obj, "-q") == 0);
  std::string out;
  CHECK(test::run_cli("diff \"" + a + "\" \"" + b + "\"", &out) == 0);
  CHECK(out.find("31 frames compared") != std::string::npos);

  // docs/FORMATS.md: a VAT bake is within sqrt(3) * error.max_decoded_error of the
  // double bake per vertex, and its volume differs by the two reports' drifts.
  const json d = json::parse(volskin::read_file(a + "/vat.json"));
  const double position = std::sqrt(3.0) * d["error"]["max_decoded_error"].get<double>();
  auto max_drift = [](const std::string& dir) {
    double m = 0;
    for (const volskin::FrameRow& r : volskin::read_report(dir + "/volume.csv")) m = std::max(m, std::fabs(r.exact_drift));
    return m;
  };
  const double drift_obj = max_drift(obj), volume = (max_drift(a) + drift_obj) / (1 - drift_obj);
  CHECK(position > 0);
  CHECK(position < 1e-3);
  const volskin::DiffResult r = volskin::diff_bakes(obj, a, {.tolerance_position = position, .tolerance_volume = volume});
  CHECK(r.within_tolerance);
  CHECK(r.differences.empty());
  CHECK(r.frames.size() == 31);
  CHECK(r.frames[r.worst_frame].max_distance > 0);  // half is not exact
  char args[128];
  std::snprintf(args, sizeof args, " --tolerance-position %.17g --tolerance-volume %.17g", position, volume);
  CHECK(test::run_cli("diff \"" + obj + "\" \"" + a + "\"" + args, &out) == 0);
  CHECK(test::run_cli("diff \"" + obj + "\" \"" + a + "\"", &out) == 1);  // default 1e-6: half moved vertices more

  // bake --check against a VAT golden bake.
  const std::string again = test::scratch_dir("cli_vat_check");
  CHECK(bake(again, "-q --format vat --check \"" + a + "\"") == 0);
  CHECK(bake(again, "-q --format vat --vat-precision float --check \"" + a + "\"") == 1);

  // Two bakes in one folder are trouble: which frames would be compared?
  fs::copy_file(obj + "/frame_0000.obj", again + "/frame_0000.obj");
  CHECK(test::run_cli("diff \"" + a + "\" \"" + again + "\"", &out) == 2);
  CHECK(out.find("both vat.json and frame files") != std::string::npos);

  // A damaged description is trouble, named.
  std::ofstream(b + "/vat.json") << "{\"format\": \"volskin-vat\", \"version\": 1, \"vertex_count\": 1075}";
  CHECK(test::run_cli("diff \"" + a + "\" \"" + b + "\"", &out) == 2);
  CHECK(out.find("vat.json") != std::string::npos);
  CHECK(out.find("frame_count") != std::string::npos);
}
