// Every kind of .glb volskin writes, checked by the Khronos glTF-Validator.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/wait.h>

#include "core/file_util.h"
#include "gltf/accessor.h"
#include "output/glb_sequence.h"
#include "output/gltf_out_support.h"
#include "rig/skinning.h"
#include "test_support.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

using namespace gltf_test;
namespace fs = std::filesystem;

namespace {

bool validator_missing(const std::string& dir) {
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    std::cout << "SKIPPED: glTF-Validator check: node is not installed (scripts/dev/install_validator.sh)\n";
    return true;
  }
  if (!fs::exists(dir + "/node_modules/gltf-validator/package.json")) {
    std::cout << "SKIPPED: glTF-Validator check: gltf-validator is not installed in " << dir
              << "/node_modules (scripts/dev/install_validator.sh)\n";
    return true;
  }
  return false;
}

// Runs the validator on `files`: every one must have zero errors.
void check_valid(const std::string& dir, const std::vector<std::string>& files) {
  std::string cmd = "VOLSKIN_VALIDATOR_DIR=\"" + dir + "\" node \"" + std::string(VOLSKIN_SCRIPTS) +
                    "/ci/validate_gltf.mjs\"";
  for (const auto& f : files) cmd += " \"" + f + "\"";
  cmd += " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string report;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) report.append(buf, n);
  const int status = pclose(pipe);
  std::cout << report;
  INFO(report);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  // One summary line per file.
  size_t lines = 0;
  for (const auto& f : files) lines += report.find(f + ": errors 0,") != std::string::npos;
  CHECK(lines == files.size());
}

// The characters volskin ships (testdata/, its features/) and, when present,
// the shared real ones (one file each: the .glb, else the .gltf).
std::vector<std::string> every_character() {
  std::vector<std::string> all;
  for (const std::string d : {test::testdata(""), test::testdata("features")})
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().extension() == ".gltf" || e.path().extension() == ".glb") all.push_back(e.path().string());
  if (test::shared_assets_available("validating the shared characters' rigs and glb frames"))
    for (const auto& a : fs::directory_iterator(test::asset(""))) {
      const fs::path binary = a.path() / "glTF-Binary" / (a.path().filename().string() + ".glb");
      const fs::path text = a.path() / "glTF" / (a.path().filename().string() + ".gltf");
      if (fs::exists(binary)) all.push_back(binary.string());
      else if (fs::exists(text)) all.push_back(text.string());
    }
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace

TEST_CASE("every bundled and shared character's rig (every clip) and glb frames pass the glTF-Validator") {
  const std::string dir = validator_dir();
  if (validator_missing(dir)) return;
  std::vector<std::string> files;
  for (const std::string& in : every_character()) {
    CAPTURE(in);
    const std::string stem = fs::path(in).stem().string();
    for (const std::string format : {"rig", "glb"}) {
      const std::string out = test::scratch_dir("validate_" + format + "_" + stem);
      std::string log;
      const int code = test::run_cli("bake \"" + in + "\" -qq --force -o \"" + out + "\" --format " + format +
                                         " --animation all --fps 2 --oracle off",
                                     &log);
      INFO(log);
      REQUIRE(code == 0);
      for (const auto& e : fs::recursive_directory_iterator(out))
        if (e.path().extension() == ".glb") files.push_back(e.path().string());
    }
  }
  REQUIRE(!files.empty());
  check_valid(dir, files);
}

TEST_CASE("every glb written passes the Khronos glTF-Validator with zero errors") {
  const std::string dir = validator_dir();
  if (validator_missing(dir)) return;
  const std::string out = test::scratch_dir("validator");
  check_valid(dir, write_all(out));
}
