// The streaming OpenEXR writer: round trips in several write_rows calls
// (float bit for bit, half = the correctly rounded half), the header read back
// (ZIP, scanlines, one level), no file left behind on failure, refusals, and
// memory that does not grow with the rows written.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <vector>

#include "output/half_reference.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "formats/vat/exr_read.h"
#include "formats/vat/exr_stream.h"

using namespace volskin;
namespace fs = std::filesystem;

namespace {

// Files in `dir` (names), to see what a writer leaves behind.
std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Values spread over magnitudes and signs, with the awkward ones in.
std::vector<float> test_values(size_t count, unsigned seed, float scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-30, 15);
  std::vector<float> v(count);
  for (size_t i = 0; i < count; ++i) v[i] = std::ldexp(unit(rng), exponent(rng)) * scale;
  const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 65504.0f, -65504.0f, 65519.0f,
                           std::ldexp(1.0f, -14),  // the smallest normal half
                           std::ldexp(1.0f, -24),  // the smallest subnormal half
                           std::ldexp(1.0f, -25),  // a tie between 0 and 2^-24: goes to 0
                           3.0e-08f,
                           1.0f + std::ldexp(1.0f, -11),  // a tie between 1 and 1 + 2^-10: goes to 1
                           3.14159265f};
  for (size_t i = 0; i < sizeof special / sizeof special[0] && i < count; ++i) v[i] = special[i];
  return v;
}

size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * size_t(::sysconf(_SC_PAGESIZE));
}

}  // namespace

TEST_CASE("exr stream: float round trip in several calls is bit exact, the header says ZIP, scanlines, one level") {
  const std::string dir = test::scratch_dir("exr_float");
  const int w = 7, h = 10;
  std::vector<float> values = test_values(size_t(w) * h * 4, 1, 1.0f);
  values[5] = 1e30f;
  values[6] = -3.4e38f;
  values[7] = 1e-42f;  // float subnormal
  const std::string path = dir + "/f.exr";
  {
    ExrStreamWriter out(path, w, h, ExrPrecision::Float);
    out.write_rows(values.data(), 3);
    out.write_rows(values.data() + 3 * w * 4, 0);
    out.write_rows(values.data() + 3 * w * 4, 3);
    CHECK(out.rows_written() == 6);
    CHECK_FALSE(fs::exists(path));  // only the temporary file so far
    out.write_rows(values.data() + 6 * w * 4, 4);
    out.finish();
  }
  CHECK(listing(dir) == std::vector<std::string>{"f.exr"});
  const ExrImage back = read_exr_rgba(path);
  CHECK(back.info.width == w);
  CHECK(back.info.height == h);
  CHECK(back.info.float32);
  CHECK_FALSE(back.info.half);
  CHECK(back.info.compression == "zip");
  CHECK_FALSE(back.info.tiled);
  CHECK_FALSE(back.info.mipmapped);
  CHECK(back.info.increasing_y);
  CHECK(back.info.channels == std::vector<std::string>{"A", "B", "G", "R"});
  REQUIRE(back.rgba.size() == values.size());
  CHECK(std::memcmp(back.rgba.data(), values.data(), values.size() * sizeof(float)) == 0);
}

TEST_CASE("exr stream: half stores the correctly rounded half of each value") {
  const std::string dir = test::scratch_dir("exr_half");
  const int w = 33, h = 17;
  const std::vector<float> values = test_values(size_t(w) * h * 4, 2, 1.0f);
  const std::string path = dir + "/h.exr";
  ExrStreamWriter out(path, w, h, ExrPrecision::Half);
  for (int row = 0; row < h; row += 5) out.write_rows(values.data() + size_t(row) * w * 4, std::min(5, h - row));
  out.finish();
  const ExrImage back = read_exr_rgba(path);
  CHECK(back.info.half);
  CHECK(back.info.compression == "zip");
  CHECK_FALSE(back.info.tiled);
  REQUIRE(back.rgba.size() == values.size());
  size_t wrong = 0, inexact = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double expected = test::nearest_half(values[i]);
    if (double(back.rgba[i]) != expected || std::signbit(back.rgba[i]) != std::signbit(expected)) ++wrong;
    if (double(back.rgba[i]) != double(values[i])) ++inexact;
  }
  CHECK(wrong == 0);
  CHECK(inexact > values.size() / 2);  // the values really needed rounding
  // The tie 1 + 2^-11 goes to the even neighbour 1; 2^-25 ties to 0.
  CHECK(back.rgba[11] == 1.0f);
  CHECK(back.rgba[9] == 0.0f);
}

TEST_CASE("exr stream: values that are halves already pass through unchanged") {
  const std::string dir = test::scratch_dir("exr_half_exact");
  const int w = 256, h = 4;
  std::vector<float> values(size_t(w) * h * 4);
  for (size_t i = 0; i < values.size(); ++i) {
    const uint16_t bits = uint16_t((i * 40503u) % 0x7C00u);  // spread over all finite halves
    values[i] = float((i % 2 ? -1 : 1) * test::half_value(bits));
  }
  const std::string path = dir + "/e.exr";
  ExrStreamWriter out(path, w, h, ExrPrecision::Half);
  out.write_rows(values.data(), h);
  out.finish();
  const ExrImage back = read_exr_rgba(path);
  CHECK(std::memcmp(back.rgba.data(), values.data(), values.size() * sizeof(float)) == 0);
}

TEST_CASE("exr stream: no file is left behind without finish(), or when finish() finds rows missing") {
  const std::string dir = test::scratch_dir("exr_cleanup");
  std::vector<float> row(8 * 4, 0.5f);
  {
    ExrStreamWriter out(dir + "/a.exr", 8, 4, ExrPrecision::Half);
    out.write_rows(row.data(), 1);
    const auto during = listing(dir);
    REQUIRE(during.size() == 1);
    CHECK(during[0].rfind(".a.exr.tmp", 0) == 0);  // the pattern prepare_output_dir cleans up
  }
  CHECK(listing(dir).empty());
  {
    ExrStreamWriter out(dir + "/b.exr", 8, 4, ExrPrecision::Float);
    out.write_rows(row.data(), 1);
    CHECK_THROWS_AS(out.finish(), OutputError);
    CHECK(listing(dir).empty());
  }
  CHECK(listing(dir).empty());
  {
    ExrStreamWriter out(dir + "/c.exr", 8, 1, ExrPrecision::Half);
    out.write_rows(row.data(), 1);
    CHECK_THROWS_AS(out.write_rows(row.data(), 1), InternalError);  // past the height
    out.finish();
    CHECK_THROWS_AS(out.finish(), InternalError);
  }
  CHECK(listing(dir) == std::vector<std::string>{"c.exr"});
}

TEST_CASE("exr stream: half overflow and non-finite values are refused, naming where, nothing is written") {
  const std::string dir = test::scratch_dir("exr_refuse");
  const std::string path = dir + "/o.exr";
  ExrStreamWriter out(path, 3, 2, ExrPrecision::Half);
  std::vector<float> rows(3 * 2 * 4, 1.0f);
  rows[4 * 2 + 1] = 65519.0f;  // rounds to 65504: fine
  rows[4 * 4 + 2] = 65520.0f;  // row 1, column 1, B: rounds to infinity
  try {
    out.write_rows(rows.data(), 2);
    FAIL("65520 was accepted in half");
  } catch (const OutputError& e) {
    const std::string what = e.what();
    CHECK(what.find(path) != std::string::npos);
    CHECK(what.find("row 1, column 1, channel B") != std::string::npos);
    CHECK(what.find("65504") != std::string::npos);
  }
  CHECK(out.rows_written() == 0);
  rows[4 * 4 + 2] = -65519.9f;
  rows[3] = NAN;
  CHECK_THROWS_WITH_AS(out.write_rows(rows.data(), 2), doctest::Contains("not finite"), OutputError);
  rows[3] = 1.0f;
  out.write_rows(rows.data(), 2);  // the refused calls left the writer usable
  out.finish();
  const ExrImage back = read_exr_rgba(path);
  CHECK(back.rgba[4 * 2 + 1] == 65504.0f);
  CHECK(back.rgba[4 * 4 + 2] == -65504.0f);

  ExrStreamWriter f(dir + "/f.exr", 1, 1, ExrPrecision::Float);
  const float inf[4] = {INFINITY, 0, 0, 1};
  CHECK_THROWS_AS(f.write_rows(inf, 1), OutputError);
  const float big[4] = {1e38f, 0, 0, 1};
  f.write_rows(big, 1);
  f.finish();
}

TEST_CASE("exr stream: an unwritable folder and a bad size are OutputErrors naming the path") {
  const std::string missing = test::scratch_path("exr_no_such_folder") + "/x/y.exr";
  CHECK_THROWS_WITH_AS(ExrStreamWriter(missing, 4, 4, ExrPrecision::Half), doctest::Contains(missing.c_str()),
                       OutputError);
  const std::string dir = test::scratch_dir("exr_bad_size");
  CHECK_THROWS_AS(ExrStreamWriter(dir + "/z.exr", 0, 4, ExrPrecision::Half), OutputError);
  CHECK_THROWS_AS(ExrStreamWriter(dir + "/z.exr", 4, -1, ExrPrecision::Float), OutputError);
  CHECK(listing(dir).empty());
}

TEST_CASE("exr read: a file that is not OpenEXR is an InputError naming it") {
  const std::string dir = test::scratch_dir("exr_not_exr");
  const std::string path = dir + "/n.exr";
  std::ofstream(path) << "not an image";
  CHECK_THROWS_WITH_AS(read_exr_info(path), doctest::Contains(path.c_str()), InputError);
  CHECK_THROWS_AS(read_exr_rgba(path), InputError);
  CHECK_THROWS_AS(read_exr_info(dir + "/absent.exr"), InputError);
}

TEST_CASE("exr stream: resident memory does not grow with the rows written, and rows reach the file as they come") {
  // 2048 x 8192 half: 64 MiB of halves (128 MiB as the floats passed in) if
  // anything kept the image. The writer gets 2 rows a call, as a VAT band.
  const std::string dir = test::scratch_dir("exr_memory");
  const int w = 2048, h = 8192, band = 2;
  std::vector<float> rows(size_t(w) * band * 4);
  ExrStreamWriter out(dir + "/m.exr", w, h, ExrPrecision::Half);
  auto fill = [&](int first_row) {
    for (size_t i = 0; i < rows.size(); ++i) rows[i] = float((i * 7 + size_t(first_row) * 13) % 1000) * 0.001f;
  };
  size_t after_first_eighth = 0;
  uintmax_t file_at_eighth = 0;
  const std::string tmp = dir + "/" + listing(dir).at(0);
  for (int row = 0; row < h; row += band) {
    fill(row);
    out.write_rows(rows.data(), band);
    if (row + band == h / 8) {
      after_first_eighth = resident_bytes();
      file_at_eighth = fs::file_size(tmp);
    }
  }
  const size_t at_end = resident_bytes();
  const uintmax_t file_at_end = fs::file_size(tmp);
  out.finish();
  MESSAGE("resident after 1/8 of the rows: " << after_first_eighth / 1024 << " KiB, after all: " << at_end / 1024
                                             << " KiB; file " << file_at_eighth << " -> " << file_at_end << " bytes");
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer keeps freed blocks in quarantine, so resident memory
  // grows with every allocation and free; it measures nothing here.
  MESSAGE("resident memory not checked under AddressSanitizer");
#else
  CHECK(at_end < after_first_eighth + 16u * 1024 * 1024);
#endif
  CHECK(file_at_eighth > 0);
  CHECK(file_at_end > 4 * file_at_eighth);  // the compressed rows went to disk as they were written
}
