#include "output/obj_reader.h"

#include <charconv>

#include "volskin/errors.h"
#include "core/file_util.h"

namespace volskin {
namespace {

struct Cursor {
  const char* p;
  const char* end;
  void skip_spaces() {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  }
  bool at_line_end() {
    skip_spaces();
    return p >= end || *p == '\n';
  }
};

}  // namespace

ObjMesh read_obj(const std::string& path) {
  const std::string text = read_file(path);
  ObjMesh mesh;
  Cursor c{text.data(), text.data() + text.size()};
  size_t line = 1;
  auto fail = [&](const std::string& what) {
    throw InputError(path, "line " + std::to_string(line), what);
  };
  auto number = [&]() {
    c.skip_spaces();
    double x;
    const auto r = std::from_chars(c.p, c.end, x);
    if (r.ec != std::errc()) fail("expected a number");
    c.p = r.ptr;
    return x;
  };
  while (c.p < c.end) {
    c.skip_spaces();
    const char* start = c.p;
    while (c.p < c.end && *c.p != ' ' && *c.p != '\t' && *c.p != '\n' && *c.p != '\r') ++c.p;
    const std::string key(start, c.p);
    if (key == "v" || key == "vn") {
      auto& dst = key == "v" ? mesh.positions : mesh.normals;
      for (int k = 0; k < 3; ++k) dst.push_back(number());
    } else if (key == "vt") {
      mesh.uvs.push_back(number());
      mesh.uvs.push_back(number());
    } else if (key == "f") {
      std::vector<uint32_t> corners;
      while (!c.at_line_end()) {
        long long i;
        const auto r = std::from_chars(c.p, c.end, i);
        if (r.ec != std::errc()) fail("bad face index");
        c.p = r.ptr;
        const long long count = (long long)(mesh.positions.size() / 3);
        if (i < 0) i = count + i + 1;
        if (i < 1 || i > count) fail("face index " + std::to_string(i) + " out of range");
        corners.push_back(uint32_t(i - 1));
        while (c.p < c.end && *c.p != ' ' && *c.p != '\t' && *c.p != '\n' && *c.p != '\r') ++c.p;
      }
      if (corners.size() < 3) fail("face with fewer than 3 corners");
      for (size_t k = 1; k + 1 < corners.size(); ++k)
        mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[k], corners[k + 1]});
    }
    while (c.p < c.end && *c.p != '\n') ++c.p;  // comments and other statements
    if (c.p < c.end) ++c.p, ++line;
  }
  return mesh;
}

}  // namespace volskin
