// core/file_util: files written whole or not at all, inputs refused before
// they are read.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/file_util.h"
#include "test_support.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace {

// The names in `dir`, sorted into one line: what a failed write left behind.
std::string names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string s;
  for (const std::string& n : names) s += n + " ";
  return s;
}

}  // namespace

TEST_CASE("write_file_atomic: writes, replaces whole, leaves no temporary") {
  const fs::path dir = test::scratch_dir("core_atomic_write");
  const std::string path = (dir / "out.txt").string();
  volskin::write_file_atomic(path, "first");
  CHECK(volskin::read_file(path) == "first");
  volskin::write_file_atomic(path, std::string(100000, 'x'));
  CHECK(volskin::read_file(path) == std::string(100000, 'x'));
  volskin::write_file_atomic(path, "");
  CHECK(volskin::read_file(path).empty());
  CHECK(names_in(dir) == "out.txt ");
}

TEST_CASE("write_file_atomic: a failed write throws OutputError and leaves no half-written file") {
  const fs::path dir = test::scratch_dir("core_atomic_fail");
  // No such folder: nothing can be opened.
  CHECK_THROWS_AS(volskin::write_file_atomic((dir / "missing" / "out.txt").string(), "data"), volskin::OutputError);
  CHECK(names_in(dir).empty());
  // The target is a folder that holds a file: the rename fails after the data
  // was written, and the temporary is removed again.
  fs::create_directories(dir / "taken");
  std::ofstream(dir / "taken" / "keep.txt") << "keep";
  try {
    volskin::write_file_atomic((dir / "taken").string(), "data");
    FAIL("no error");
  } catch (const volskin::OutputError& e) {
    CHECK(std::string(e.what()).find((dir / "taken").string() + ": cannot write: ") == 0);
  }
  CHECK(names_in(dir) == "taken ");
  CHECK(volskin::read_file((dir / "taken" / "keep.txt").string()) == "keep");
}

TEST_CASE("read_file and read_file_head: regular files only, at most the bytes asked for") {
  const fs::path dir = test::scratch_dir("core_read_file");
  const std::string path = (dir / "in.bin").string();
  volskin::write_file_atomic(path, "glTF and the rest");
  CHECK(volskin::read_file_head(path, 4) == "glTF");
  CHECK(volskin::read_file_head(path, 1000) == "glTF and the rest");
  CHECK_THROWS_AS(volskin::read_file(dir.string()), volskin::InputError);
  CHECK_THROWS_AS(volskin::read_file((dir / "none").string()), volskin::InputError);
  const std::string fifo = (dir / "fifo").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_AS(volskin::read_file(fifo), volskin::InputError);  // refused, not waited on
  uint64_t size = 1;
  CHECK(volskin::input_file_problem(path, size).empty());
  CHECK(size == 17);
  CHECK(volskin::input_file_problem(fifo, size) == "is a FIFO (named pipe), not a regular file");
  CHECK(volskin::input_file_problem(dir.string(), size) == "is a directory, not a file");
  CHECK(volskin::input_file_problem((dir / "none").string(), size) == "does not exist");
}

TEST_CASE("strictly_under: below the root, not the root itself, through links") {
  const fs::path dir = test::scratch_dir("core_strictly_under");
  fs::create_directories(dir / "a" / "b");
  fs::create_directory_symlink(dir / "a", dir / "link");
  CHECK(volskin::strictly_under(dir / "a", dir / "a" / "b"));
  CHECK(volskin::strictly_under(dir / "a", dir / "a" / "b" / "not_yet"));
  CHECK_FALSE(volskin::strictly_under(dir / "a", dir / "a"));
  CHECK_FALSE(volskin::strictly_under(dir / "a", dir / "a" / ".." / "other"));
  CHECK(volskin::strictly_under(dir / "a", dir / "link" / "b"));
}
