#include "output/obj_reader.h"

#include <charconv>
#include <cmath>
#include <set>

#include "core/file_util.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool is_break(const char* p, const char* end) { return p >= end || *p == '\n' || is_space(*p); }

// Statements of the OBJ format that carry nothing volskin reads: accepted and
// skipped. Anything else is refused, so that a file of random bytes is
// malformed input rather than a mesh with fewer vertices.
bool known_statement(const std::string& key) {
  static const std::set<std::string> known = {
      "o",     "g",    "s",    "mtllib",  "usemtl", "l",    "p",      "vp",       "cstype",   "deg",     "bmat",
      "step",  "curv", "curv2", "surf",   "parm",   "trim", "hole",   "scrv",     "sp",       "end",     "con",
      "mg",    "bevel", "c_interp", "d_interp", "lod", "maplib", "usemap", "shadow_obj", "trace_obj", "ctech", "stech"};
  return known.count(key) > 0;
}

struct Parser {
  const std::string& path;
  const char* p;
  const char* end;
  size_t line = 1;
  ObjMesh mesh;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path, "line " + std::to_string(line), what);
  }
  void skip_spaces() {
    while (p < end && is_space(*p)) ++p;
  }
  bool at_line_end() {
    skip_spaces();
    return p >= end || *p == '\n';
  }
  // The token at the cursor, quoted, for messages (24 characters at most).
  std::string token_here() const {
    const char* q = p;
    while (!is_break(q, end) && q - p < 24) ++q;
    std::string s = "'";
    s.append(p, q);
    s += '\'';
    return s;
  }
  // A finite decimal number ending at white space or the end of the line
  // ("1.2.3", "0x10", "nan", "inf" and "1e999" are refused).
  double number() {
    skip_spaces();
    if (at_line_end()) fail("expected a number");
    double x;
    const auto r = std::from_chars(p, end, x);
    if (r.ec == std::errc::result_out_of_range) fail(token_here() + " is out of range");
    if (r.ec != std::errc() || !is_break(r.ptr, end)) fail(token_here() + " is not a number");
    if (!std::isfinite(x)) fail(token_here() + " is not a finite number");
    p = r.ptr;
    return x;
  }
  // Between `lo` and `hi` numbers, then the end of the line; the first
  // `stored` go to `dst` (missing ones as 0).
  void numbers(std::vector<double>& dst, size_t lo, size_t hi, size_t stored, const char* what) {
    size_t n = 0;
    double keep[3] = {0, 0, 0};
    while (!at_line_end()) {
      if (n == hi) fail(std::string("too many numbers for ") + what);
      const double x = number();
      if (n < 3) keep[n] = x;
      ++n;
    }
    if (n < lo) fail(std::string("expected ") + std::to_string(lo) + " numbers for " + what);
    dst.insert(dst.end(), keep, keep + stored);
  }
  // One index of a face corner: 1-based or negative (relative), within `count`.
  uint32_t index(size_t count, const char* what) {
    long long i;
    const auto r = std::from_chars(p, end, i);
    if (r.ec != std::errc()) fail(std::string("bad ") + what + " index " + token_here());
    p = r.ptr;
    if (i < 0) i = (long long)count + i + 1;
    if (i < 1 || i > (long long)count)
      fail(std::string(what) + " index " + std::to_string(i) + " out of range (" + std::to_string(count) + ")");
    return uint32_t(i - 1);
  }
  // v, v/t, v//n or v/t/n.
  uint32_t corner() {
    const uint32_t v = index(mesh.positions.size() / 3, "vertex");
    if (p < end && *p == '/') {
      ++p;
      if (p < end && *p != '/') index(mesh.uvs.size() / 2, "texture");
      if (p < end && *p == '/') {
        ++p;
        index(mesh.normals.size() / 3, "normal");
      }
    }
    if (!is_break(p, end)) fail("bad face corner " + token_here());
    return v;
  }
  void face() {
    std::vector<uint32_t> corners;
    while (!at_line_end()) corners.push_back(corner());
    if (corners.size() < 3) fail("face with fewer than 3 corners");
    for (size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[k], corners[k + 1]});
  }
  void statement() {
    const char* start = p;
    while (!is_break(p, end)) ++p;
    const std::string key(start, p);
    if (key == "v") numbers(mesh.positions, 3, 7, 3, "v");  // x y z [w] or x y z r g b
    else if (key == "vn") numbers(mesh.normals, 3, 3, 3, "vn");
    else if (key == "vt") numbers(mesh.uvs, 1, 3, 2, "vt");  // u [v [w]]: u, v kept
    else if (key == "f") face();
    else if (!key.empty() && key[0] != '#' && !known_statement(key))
      fail("unknown statement '" + key.substr(0, 24) + "' (not an OBJ file?)");
    // The rest of a comment or of a statement volskin skips (names may be UTF-8).
    for (; p < end && *p != '\n'; ++p)
      if ((unsigned char)*p < 0x20 && *p != '\t' && *p != '\r') fail("control character in the text (not an OBJ file?)");
  }
};

}  // namespace

ObjMesh parse_obj(const std::string& text, const std::string& path) {
  Parser ps{path, text.data(), text.data() + text.size(), 1, {}};
  while (ps.p < ps.end) {
    ps.skip_spaces();
    ps.statement();
    if (ps.p < ps.end) ++ps.p, ++ps.line;
  }
  return std::move(ps.mesh);
}

ObjMesh read_obj(const std::string& path) { return parse_obj(read_file(path), path); }

}  // namespace volskin
