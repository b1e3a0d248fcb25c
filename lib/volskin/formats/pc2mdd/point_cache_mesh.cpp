#include "formats/pc2mdd/point_cache_mesh.h"

#include "core/float_format.h"

namespace volskin {

std::vector<uint32_t> point_cache_vertices(const Character& ch) {
  std::vector<uint8_t> used(ch.vertex_count(), 0);
  for (uint32_t v : ch.triangles) used[v] = 1;
  std::vector<uint32_t> vertices;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v)
    if (used[v]) vertices.push_back(v);
  return vertices;
}

namespace {

void append_xyz(std::string& out, const char* tag, double x, double y, double z) {
  out += tag;
  append_double(out, x);
  out += ' ';
  append_double(out, y);
  out += ' ';
  append_double(out, z);
  out += '\n';
}

}  // namespace

std::string point_cache_mesh_obj(const Character& ch, const std::vector<uint32_t>& vertices,
                                 const ObjMaterials& materials, const std::string& header) {
  std::string out = header;
  if (!materials.mtllib.empty()) out += "mtllib " + materials.mtllib + "\n";
  // 1-based OBJ indices of the cache's points; vt only where there are UVs.
  std::vector<uint32_t> index(ch.vertex_count(), 0), vt(ch.vertex_count(), 0);
  uint32_t next_vt = 1;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const double* p = &ch.rest_positions[size_t(vertices[i]) * 3];
    append_xyz(out, "v ", p[0], p[1], p[2]);
    index[vertices[i]] = uint32_t(i + 1);
  }
  for (uint32_t v : vertices) {
    if (!ch.has_uv[v]) continue;
    vt[v] = next_vt++;
    out += "vt ";
    append_float(out, ch.uvs[size_t(v) * 2]);
    out += ' ';
    append_double(out, 1.0 - double(ch.uvs[size_t(v) * 2 + 1]));  // OBJ's origin is bottom-left
    out += '\n';
  }
  out += "s 1\n";
  for (size_t p = 0; p < ch.primitives.size(); ++p) {
    const PrimitiveRange& r = ch.primitives[p];
    out += "g node_" + std::to_string(ch.instances[size_t(r.instance)].node) + "_primitive_" +
           std::to_string(r.primitive) + "\n";
    if (p < materials.usemtl.size() && !materials.usemtl[p].empty()) out += "usemtl " + materials.usemtl[p] + "\n";
    for (uint32_t t = r.first_triangle; t < r.first_triangle + r.triangle_count; ++t) {
      out += 'f';
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = ch.triangles[size_t(t) * 3 + size_t(k)];
        out += ' ' + std::to_string(index[v]);
        if (vt[v]) out += '/' + std::to_string(vt[v]);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace volskin
