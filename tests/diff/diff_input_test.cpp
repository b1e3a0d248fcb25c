// volskin diff on malformed input: unreadable or malformed is exit 2 and names
// the file, NaN anywhere never passes, tolerances must be finite and >= 0, an
// incomplete folder is a difference; one line per kind of difference.
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/diff.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;
using namespace volskin;

namespace {

std::string bake_elbow(const std::string& name, const std::string& args = "") {
  const std::string dir = test::scratch_dir(name);
  REQUIRE(test::run_cli("bake \"" + test::testdata("elbow.gltf") + "\" -qq --force -o \"" + dir + "\" " + args) == 0);
  return dir;
}

// A copy of bake `src` in a fresh folder, for editing.
std::string copy_of(const std::string& src, const std::string& name) {
  const std::string dir = test::scratch_dir(name);
  fs::copy(src, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return dir;
}

int diff(const std::string& a, const std::string& b, std::string* out = nullptr, const std::string& extra = "") {
  return test::run_cli("diff \"" + a + "\" \"" + b + "\" " + extra, out);
}

// Replaces the `n`-th line starting with `prefix` of `path` by `line`.
void edit_line(const std::string& path, const std::string& prefix, size_t n, const std::string& line) {
  std::string text = read_file(path), out;
  size_t at = 0, seen = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(at, end - at);
    if (l.rfind(prefix, 0) == 0 && seen++ == n) l = line;
    out += l + (end < text.size() ? "\n" : "");
    at = end + 1;
  }
  write_file_atomic(path, out);
}

}  // namespace

TEST_CASE("diff: a malformed OBJ frame is trouble (exit 2) naming the file, whatever the other side holds") {
  const std::string a = bake_elbow("din_a");
  struct Case {
    const char* what;
    std::string line;  // the new 4th "v " line
  };
  for (const Case& c : {Case{"nan", "v nan 0.25 0"}, Case{"inf", "v inf 0.25 0"}, Case{"1e999", "v 1e999 0.25 0"},
                        Case{"1.2.3", "v 1.2.3 0.25 0"}, Case{"0x10", "v 0x10 0.25 0"}, Case{"short", "v 0.5 0.25"},
                        Case{"garbage", "v 0.5 0.25 0 abc"}}) {
    CAPTURE(c.what);
    const std::string b = copy_of(a, "din_b");
    edit_line(b + "/frame_0007.obj", "v ", 3, c.line);
    std::string out;
    CHECK(diff(a, b, &out) == 2);
    CHECK(out.find("frame_0007.obj") != std::string::npos);
    CHECK(out.find("line ") != std::string::npos);
    // As two files, too.
    CHECK(diff(a + "/frame_0007.obj", b + "/frame_0007.obj") == 2);
  }
}

TEST_CASE("diff: random bytes and truncated volskin OBJ frames are trouble, not a vertex count difference") {
  const std::string a = bake_elbow("dtr_a");
  const std::string original = read_file(a + "/frame_0003.obj");
  SUBCASE("random bytes") {
    const std::string b = copy_of(a, "dtr_b");
    std::string bytes;
    for (size_t i = 0; i < 4000; ++i) bytes += char((i * 2654435761u >> 13) & 0xff);
    write_file_atomic(b + "/frame_0003.obj", bytes);
    std::string out;
    CHECK(diff(a, b, &out) == 2);
    CHECK(out.find("frame_0003.obj") != std::string::npos);
  }
  SUBCASE("cut anywhere but at a line boundary among the faces") {
    // Every 97th byte: mid-number, mid-line and line boundaries in v, vn and vt.
    const size_t faces = original.find("\nf ");
    REQUIRE(faces != std::string::npos);
    size_t cuts = 0;
    for (size_t cut = 0; cut < faces; cut += 97) {
      CAPTURE(cut);
      const std::string b = copy_of(a, "dtr_b");
      write_file_atomic(b + "/frame_0003.obj", original.substr(0, cut));
      CHECK(diff(a, b) == 2);
      ++cuts;
    }
    CHECK(cuts > 100);
    // Among the faces, a cut mid-line is refused too; at a line boundary the
    // frame reads as one with fewer triangles (a difference, exit 1).
    const std::string b = copy_of(a, "dtr_b");
    write_file_atomic(b + "/frame_0003.obj", original.substr(0, original.size() - 5));
    CHECK(diff(a, b) == 2);
    write_file_atomic(b + "/frame_0003.obj", original.substr(0, original.rfind("\nf ") + 1));
    std::string out;
    CHECK(diff(a, b, &out) == 1);
    CHECK(out.find("topology differs") != std::string::npos);
  }
}

TEST_CASE("diff: a frame entry that is a folder, a FIFO or a link to /dev/zero is trouble, never skipped") {
  const std::string a = bake_elbow("dent_a");
  for (int kind = 0; kind < 3; ++kind) {
    CAPTURE(kind);
    const std::string b = copy_of(a, "dent_b");
    const std::string f = b + "/frame_0004.obj";
    fs::remove(f);
    if (kind == 0) fs::create_directory(f);
    if (kind == 1) REQUIRE(::mkfifo(f.c_str(), 0644) == 0);
    if (kind == 2) fs::create_symlink("/dev/zero", f);
    std::string out;
    CHECK(diff(a, b, &out) == 2);
    CHECK(out.find("frame_0004.obj") != std::string::npos);
    CHECK(out.find("not a regular file") != std::string::npos);
  }
  // A frame file given directly that is not a regular file.
  std::string out;
  CHECK(diff(a + "/frame_0001.obj", "/dev/zero", &out) == 2);
  CHECK(out.find("/dev/zero") != std::string::npos);
}

TEST_CASE("diff: empty, header-only, duplicated-row and non-finite reports are trouble") {
  const std::string a = bake_elbow("dcsv_a");
  const std::string csv = read_file(a + "/volume.csv");
  const size_t second = csv.find('\n', csv.find('\n') + 1) + 1;  // start of the row of frame 1
  const std::string row1 = csv.substr(csv.find('\n') + 1, second - csv.find('\n') - 1);
  struct Case {
    const char* what;
    std::string text;
    const char* message;
  };
  for (const Case& c : {Case{"empty", "", "empty file"}, Case{"header only", csv.substr(0, csv.find('\n') + 1), "no rows"},
                        Case{"duplicated row", csv + row1, "again"}, Case{"garbage row", csv + "1,2,3\n", "fields"},
                        Case{"bad header", "frame,time\n" + csv.substr(csv.find('\n') + 1), "header"}}) {
    CAPTURE(c.what);
    const std::string b = copy_of(a, "dcsv_b");
    write_file_atomic(b + "/volume.csv", c.text);
    std::string out;
    CHECK(diff(a, b, &out) == 2);
    CHECK(out.find("volume.csv") != std::string::npos);
    CHECK(out.find(c.message) != std::string::npos);
    CHECK(diff(a + "/volume.csv", b + "/volume.csv") == 2);
  }
  for (const char* bad : {"nan", "inf", "-inf", "NaN"}) {
    CAPTURE(bad);
    const std::string b = copy_of(a, "dcsv_b");
    std::string text = csv;
    const size_t line = text.find('\n', second) + 1;  // the row of frame 2
    const size_t field = text.find(',', text.find(',', line) + 1) + 1;  // its rest_volume
    text.replace(field, text.find(',', field) - field, bad);
    write_file_atomic(b + "/volume.csv", text);
    std::string out;
    CHECK(diff(a, b, &out) == 2);
    CHECK(out.find("not a finite number") != std::string::npos);
  }
}

TEST_CASE("diff: a report and frames that disagree are a difference naming the report") {
  const std::string a = bake_elbow("dinc_a");
  SUBCASE("an extra row") {
    const std::string b = copy_of(a, "dinc_b");
    std::string csv = read_file(b + "/volume.csv");
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    csv += "31" + last.substr(last.find(','));
    write_file_atomic(b + "/volume.csv", csv);
    std::string out;
    CHECK(diff(a, b, &out) == 1);
    CHECK(out.find("rows for frame 31") != std::string::npos);
  }
  SUBCASE("a frame file removed") {
    const std::string b = copy_of(a, "dinc_b");
    fs::remove(b + "/frame_0012.obj");
    std::string out;
    CHECK(diff(a, b, &out) == 1);
    CHECK(out.find("frame 12 only in A") != std::string::npos);
    CHECK(out.find("rows for frame 12") != std::string::npos);
  }
}

TEST_CASE("diff: tolerances must be finite and >= 0, named by their flag") {
  const std::string a = bake_elbow("dtol_a"), b = bake_elbow("dtol_b", "--correction none");
  for (const char* flag : {"--tolerance-position", "--tolerance-position-relative", "--tolerance-volume"})
    for (const char* value : {"nan", "inf", "-1"}) {
      CAPTURE(flag);
      CAPTURE(value);
      std::string out;
      CHECK(diff(a, b, &out, std::string(flag) + " " + value) == 2);
      CHECK(out.find(flag) != std::string::npos);
    }
  CHECK_THROWS_AS(diff_bakes(a, b, DiffOptions{NAN, 0, 1e-6}), OptionError);
}

TEST_CASE("diff: one line per kind of difference, positions not compared said so, never nan") {
  const std::string a = bake_elbow("dline_a"), b = bake_elbow("dline_b", "--fps 20 --correction none");
  std::string out;
  CHECK(diff(a, b, &out) == 1);
  size_t lines = out.rfind("differs: ", 0) == 0;
  for (size_t at = out.find("\ndiffers: "); at != std::string::npos; at = out.find("\ndiffers: ", at + 1)) ++lines;
  // Paired by time (both record times): frame count, frame times, A's and B's
  // frames at times the other lacks, positions, volumes.
  CHECK(lines == 6);
  CHECK(out.find("frame times differ: A every 0.0333 s (30 fps), B every 0.05 s (20 fps); compared at the 11 common "
                 "times") != std::string::npos);
  CHECK(out.find("frames 1-2, 4-5, 7-8") != std::string::npos);
  CHECK(out.find("positions differ beyond tolerance in frames 3, 6, 9") != std::string::npos);
  CHECK(out.find("volumes differ beyond tolerance in frames 3, 6, 9") != std::string::npos);
  CHECK(out.find("extent") != std::string::npos);
  // Reports alone: no positions, and no "nan" printed for them.
  CHECK(diff(a + "/volume.csv", a + "/volume.csv", &out) == 0);
  CHECK(out.find("positions not compared") != std::string::npos);
  CHECK(out.find("nan") == std::string::npos);
  const DiffResult r = diff_bakes(a + "/volume.csv", a + "/volume.csv", DiffOptions{});
  CHECK_FALSE(r.positions_compared);
  CHECK(std::isnan(r.frames[0].max_distance));
}

TEST_CASE("diff: --tolerance-position-relative compares float32 glb frames with OBJ") {
  const std::string obj = bake_elbow("drel_obj"), glb = bake_elbow("drel_glb", "--format glb");
  const DiffResult r = diff_bakes(obj, glb, DiffOptions{0, 0, 1});
  REQUIRE(r.positions_compared);
  REQUIRE(r.frames.size() == 31);
  const double worst = r.frames[r.worst_frame].max_distance;
  MESSAGE("glb vs OBJ, elbow: worst distance " << worst << ", extent " << r.max_extent << ", ratio " << worst / r.max_extent);
  CHECK(worst > 0);               // float32 rounding moved something
  CHECK(worst < 1e-7 * r.max_extent);  // by less than the documented bound
  CHECK_FALSE(diff_bakes(obj, glb, DiffOptions{1e-12, 0, 1}).within_tolerance);
  CHECK(diff_bakes(obj, glb, DiffOptions{1e-12, 1e-7, 1}).within_tolerance);
  CHECK(diff(obj, glb, nullptr, "--tolerance-position 0 --tolerance-position-relative 1e-7 --tolerance-volume 1e-6") == 0);
}
