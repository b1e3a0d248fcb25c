// --up / --scale through a farm: plan + every task + merge of obj, rig and vat
// with --up z --scale 100 is the one-machine bake byte for byte (the rig's
// root node, the VAT's mapped rest pose at the merge).
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <string>

#include "core/file_util.h"
#include "farm_cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

// Every file under `dir` by relative path, the folders' records left out.
std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != ".volskin-bake.json")
      files[fs::relative(e.path(), dir).string()] = volskin::read_file(e.path().string());
  return files;
}

}  // namespace

TEST_CASE("farm CLI: --up z --scale 100 merges to the one-machine bake, byte for byte (obj, rig, vat)") {
  const std::string in = test::quoted(test::testdata("elbow.gltf"));
  for (const char* format : {"obj", "rig", "vat"}) {
    CAPTURE(format);
    const std::string farm = test::scratch_dir(std::string("axes_farm_") + format);
    const std::string one = test::scratch_dir(std::string("axes_one_") + format);
    const std::string opts = std::string("--up z --scale 100 --format ") + format;
    test::run_farm_tasks(farm, test::plan_farm(in, farm, 12, opts));
    std::string out;
    REQUIRE(test::run_cli("merge " + test::quoted(farm), &out) == 0);
    REQUIRE(test::run_cli("bake -q " + in + " -o " + test::quoted(one) + " " + opts, &out) == 0);
    const auto merged = files_of(farm + "/elbow"), whole = files_of(one);
    CHECK(merged.size() == whole.size());
    CHECK(merged == whole);
    // And the axes did change the files.
    const std::string plain = test::scratch_dir(std::string("axes_plain_") + format);
    REQUIRE(test::run_cli("bake -q " + in + " -o " + test::quoted(plain) + " --format " + format, &out) == 0);
    CHECK(files_of(plain) != whole);
  }
}
