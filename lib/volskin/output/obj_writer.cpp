#include "output/obj_writer.h"

#include "core/float_format.h"

namespace volskin {

ObjWriter::ObjWriter(const Character& ch) : vertex_count_(ch.vertex_count()) {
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
  const uint32_t nt = ch.triangle_count();
  for (uint32_t t = 0; t < nt; ++t) {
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

void ObjWriter::format(const double* positions, const double* normals, const std::string& header,
                       std::string& out) const {
  out.clear();
  out += header;
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    out += "v ";
    append_double(out, positions[v * 3]);
    out += ' ';
    append_double(out, positions[v * 3 + 1]);
    out += ' ';
    append_double(out, positions[v * 3 + 2]);
    out += '\n';
  }
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    // Normals need no round trip; float precision keeps the files small.
    out += "vn ";
    append_float(out, float(normals[v * 3]));
    out += ' ';
    append_float(out, float(normals[v * 3 + 1]));
    out += ' ';
    append_float(out, float(normals[v * 3 + 2]));
    out += '\n';
  }
  out += shared_;
}

}  // namespace volskin
