#include "output/obj_writer.h"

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
