// The OBJ text of a frame: every number exactly as append_double (positions)
// and append_float (normals) write it, whatever the buffering.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/float_format.h"
#include "formats/obj/obj_writer.h"
#include "test_support.h"

using namespace volskin;

TEST_CASE("OBJ writer: positions and normals are the shortest round-trip text, number by number") {
  // Enough vertices that the text spans many 64 KB blocks; values of every kind.
  const size_t n = 20000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-330, 310);
  const double special[] = {0.0, -0.0, 1.0, -1.0, 1e22, 1e23, 123456789012345678.0, 5e-324, -2.2250738585072014e-308,
                            std::numeric_limits<double>::max(), 0.1, 1e-5, 123.456, 1e15, 9007199254740993.0};
  std::vector<double> pos(n * 3), normals(n * 3);
  for (size_t i = 0; i < pos.size(); ++i) {
    pos[i] = i < std::size(special) ? special[i] : (i % 3 == 0 ? u(rng) * std::pow(10.0, e(rng)) : u(rng) * 3);
    normals[i] = i < std::size(special) ? special[i] : u(rng);
  }
  std::vector<uint32_t> tris = {0, 1, 2};
  const Character ch = test::rigid_character(pos, tris);
  const ObjWriter writer(ch);
  std::string text;
  writer.format(pos.data(), normals.data(), "# header\n", text);
  std::string want = "# header\n";
  for (size_t v = 0; v < n; ++v) {
    want += "v ";
    for (int k = 0; k < 3; ++k) {
      append_double(want, pos[v * 3 + size_t(k)]);
      want += k < 2 ? ' ' : '\n';
    }
  }
  for (size_t v = 0; v < n; ++v) {
    want += "vn ";
    for (int k = 0; k < 3; ++k) {
      append_float(want, float(normals[v * 3 + size_t(k)]));
      want += k < 2 ? ' ' : '\n';
    }
  }
  REQUIRE(text.size() > want.size());
  CHECK(text.compare(0, want.size(), want) == 0);
  // Then the groups (o per skinned node, g per primitive) and the face.
  const std::string rest = text.substr(want.size());
  const std::string face = "f 1//1 2//2 3//3\n";
  REQUIRE(rest.size() >= face.size());
  CHECK(rest.compare(rest.size() - face.size(), std::string::npos, face) == 0);
  std::istringstream groups(rest.substr(0, rest.size() - face.size()));
  for (std::string line; std::getline(groups, line);) CHECK((line.rfind("o ", 0) == 0 || line.rfind("g ", 0) == 0));
  // The buffer is reused: a second frame gives the same text again.
  std::string again = "stale";
  writer.format(pos.data(), normals.data(), "# header\n", again);
  CHECK(again == text);
}
