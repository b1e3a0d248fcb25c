#include "formats/obj/obj_writer.h"

#include <charconv>
#include <cstring>

#include "core/float_format.h"

namespace volskin {

ObjWriter::ObjWriter(const Character& ch, const ObjMaterials& materials)
    : vertex_count_(ch.vertex_count()), mtllib_(materials.mtllib) {
  // vt indices only exist for vertices with UVs.
  std::vector<uint32_t> vt_index(vertex_count_, 0);
  uint32_t next = 1;
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    if (!ch.has_uv[v]) continue;
    vt_index[v] = next++;
    shared_ += "vt ";
    append_float(shared_, ch.uvs[v * 2]);
    shared_ += ' ';
    append_double(shared_, 1.0 - double(ch.uvs[v * 2 + 1]));
    shared_ += '\n';
  }
  // Faces primitive by primitive: `o` per skinned node, `g` and `usemtl` per
  // primitive, so a DCC shows the parts and their materials.
  const uint32_t nt = ch.triangle_count();
  size_t primitive = 0;
  int instance = -1;
  for (uint32_t t = 0; t < nt; ++t) {
    for (; primitive < ch.primitives.size() && ch.primitives[primitive].first_triangle <= t; ++primitive)
      group_lines(ch, primitive, materials, instance);
    shared_ += 'f';
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = ch.triangles[t * 3 + uint32_t(k)];
      const std::string idx = std::to_string(v + 1);
      shared_ += ' ';
      shared_ += idx;
      shared_ += '/';
      if (vt_index[v]) shared_ += std::to_string(vt_index[v]);
      shared_ += '/';
      shared_ += idx;
    }
    shared_ += '\n';
  }
}

namespace {

// A name on an o/g line: the rest of the line, so no line breaks.
std::string line_name(const std::string& name, const std::string& fallback) {
  std::string s;
  for (char c : name) s += (unsigned char)c < ' ' ? '_' : c;
  return s.empty() ? fallback : s;
}

// Lines are formatted into a stack block and appended 64 KB at a time: one
// memcpy per block instead of a capacity check and a small copy per number.
class BlockWriter {
public:
  explicit BlockWriter(std::string& out) : out_(out) {}
  ~BlockWriter() { flush(); }
  // Room for one line of three numbers (at most 24 characters each).
  char* line() {
    if (end_ - p_ < 96) flush();
    return p_;
  }
  void done(char* p) { p_ = p; }

private:
  void flush() {
    out_.append(block_, size_t(p_ - block_));
    p_ = block_;
  }
  std::string& out_;
  char block_[65536];
  char* p_ = block_;
  char* const end_ = block_ + sizeof block_;
};

template <class T>
char* put_line(char* p, const char* tag, size_t tag_len, T x, T y, T z) {
  std::memcpy(p, tag, tag_len);
  p += tag_len;
  p = std::to_chars(p, p + 24, x).ptr;
  *p++ = ' ';
  p = std::to_chars(p, p + 24, y).ptr;
  *p++ = ' ';
  p = std::to_chars(p, p + 24, z).ptr;
  *p++ = '\n';
  return p;
}

}  // namespace

void ObjWriter::group_lines(const Character& ch, size_t p, const ObjMaterials& materials, int& instance) {
  const PrimitiveRange& r = ch.primitives[p];
  const Instance& inst = ch.instances[size_t(r.instance)];
  const std::string node = line_name(ch.nodes[size_t(inst.node)].name, "node_" + std::to_string(inst.node));
  if (r.instance != instance) shared_ += "o " + node + "\n";
  instance = r.instance;
  shared_ += "g " + node + "_primitive_" + std::to_string(r.primitive) + "\n";
  if (p < materials.usemtl.size() && !materials.usemtl[p].empty()) shared_ += "usemtl " + materials.usemtl[p] + "\n";
}

void ObjWriter::format(const double* positions, const double* normals, const std::string& header,
                       std::string& out) const {
  out.clear();
  out += header;
  if (!mtllib_.empty()) out += "mtllib " + mtllib_ + "\n";
  {
    BlockWriter w(out);
    // Shortest round trip (std::to_chars), as append_double writes them.
    for (uint32_t v = 0; v < vertex_count_; ++v) {
      const double* p = positions + size_t(v) * 3;
      w.done(put_line(w.line(), "v ", 2, p[0], p[1], p[2]));
    }
    // Normals need no round trip; float precision keeps the files small.
    for (uint32_t v = 0; v < vertex_count_; ++v) {
      const double* n = normals + size_t(v) * 3;
      w.done(put_line(w.line(), "vn ", 3, float(n[0]), float(n[1]), float(n[2])));
    }
  }
  out += shared_;
}

}  // namespace volskin
