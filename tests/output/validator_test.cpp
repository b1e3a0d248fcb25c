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

TEST_CASE("every glb written passes the Khronos glTF-Validator with zero errors") {
  const std::string dir = validator_dir();
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    std::cout << "SKIPPED: glTF-Validator check: node is not installed (scripts/install_validator.sh)\n";
    return;
  }
  if (!fs::exists(dir + "/node_modules/gltf-validator/package.json")) {
    std::cout << "SKIPPED: glTF-Validator check: gltf-validator is not installed in " << dir
              << "/node_modules (scripts/install_validator.sh)\n";
    return;
  }
  const std::string out = test::scratch_dir("validator");
  const std::vector<std::string> files = write_all(out);
  std::string cmd = "VOLSKIN_VALIDATOR_DIR=\"" + dir + "\" node \"" + std::string(VOLSKIN_SCRIPTS) +
                    "/validate_gltf.mjs\"";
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
