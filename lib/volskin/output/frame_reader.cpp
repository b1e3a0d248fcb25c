#include "output/frame_reader.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "core/strings.h"
#include "gltf/accessor.h"
#include "gltf/reader.h"
#include "volskin/errors.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;

namespace volskin {

ObjMesh frame_from_model(const tinygltf::Model& model, const std::string& path, std::vector<double>* texcoord1) {
  ObjMesh out;
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const int mesh = model.nodes[n].mesh;
    if (mesh < 0 || size_t(mesh) >= model.meshes.size()) continue;
    for (size_t p = 0; p < model.meshes[size_t(mesh)].primitives.size(); ++p) {
      const auto& prim = model.meshes[size_t(mesh)].primitives[p];
      const std::string field = "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
      const auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) throw InputError(path, field + ".attributes", "has no POSITION");
      const AccessorData pos = read_accessor(model, it->second, path, field + ".attributes.POSITION");
      if (pos.components != 3) throw InputError(path, field + ".attributes.POSITION", "is not VEC3");
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        throw InputError(path, field + ".mode", "not triangles (volskin writes TRIANGLES)");
      const uint32_t base = uint32_t(out.positions.size() / 3);
      out.positions.insert(out.positions.end(), pos.values.begin(), pos.values.end());
      if (texcoord1) {
        const auto uv = prim.attributes.find("TEXCOORD_1");
        if (uv == prim.attributes.end()) throw InputError(path, field + ".attributes", "has no TEXCOORD_1");
        const AccessorData t = read_accessor(model, uv->second, path, field + ".attributes.TEXCOORD_1");
        if (t.components != 2 || t.count != pos.count)
          throw InputError(path, field + ".attributes.TEXCOORD_1", "is not one VEC2 per vertex");
        texcoord1->insert(texcoord1->end(), t.values.begin(), t.values.end());
      }
      if (prim.indices >= 0) {
        const AccessorData ind = read_accessor(model, prim.indices, path, field + ".indices");
        for (double i : ind.values) {
          if (i >= double(pos.count)) throw InputError(path, field + ".indices", "index out of range");
          out.triangles.push_back(base + uint32_t(i));
        }
      } else {
        for (uint32_t i = 0; i < pos.count; ++i) out.triangles.push_back(base + i);
      }
      if (out.triangles.size() % 3) throw InputError(path, field, "not a triangle list");
    }
  }
  return out;
}

ObjMesh read_gltf_mesh(const std::string& path, std::vector<double>* texcoord1) {
  // A frame is volskin's own file: its GLB length is the file's, bytes after it are damage.
  const std::string head = read_file_head(path, 12);
  uint64_t size = 0;
  if (head.size() == 12 && std::memcmp(head.data(), "glTF", 4) == 0 && input_file_problem(path, size).empty()) {
    uint32_t length;
    std::memcpy(&length, head.data() + 8, 4);
    if (length != size)
      throw InputError(path, "", "the GLB header says " + std::to_string(length) + " bytes, the file holds " +
                                     std::to_string(size));
  }
  tinygltf::Model model;
  read_gltf_model(path, model);
  return frame_from_model(model, path, texcoord1);
}

void require_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "", "does not exist");
  if (!fs::is_regular_file(st))
    throw InputError(path, "", fs::is_directory(st) ? "is a folder, not a frame file" : "is not a regular file");
}

// volskin's own OBJ frames are checked for truncation: they end with a
// newline, have one vn per v and have faces. (A cut at a line boundary among
// the faces still reads as a frame with fewer triangles.)
ObjMesh read_obj_frame(const std::string& path) {
  const std::string text = read_file(path);
  ObjMesh m = parse_obj(text, path);
  if (text.rfind("# volskin frame ", 0) == 0) {
    if (text.back() != '\n') throw InputError(path, "", "does not end with a newline: cut short?");
    if (m.triangles.empty()) throw InputError(path, "", "has no faces: cut short?");
    if (m.normals.size() != m.positions.size())
      throw InputError(path, "", std::to_string(m.positions.size() / 3) + " v but " +
                                     std::to_string(m.normals.size() / 3) + " vn lines: cut short?");
  }
  return m;
}

double frame_volume(const ObjMesh& mesh) {
  MeshArrays arrays;
  arrays.positions = mesh.positions.data();
  arrays.vertex_count = uint32_t(mesh.positions.size() / 3);
  arrays.triangles = mesh.triangles.data();
  arrays.triangle_count = uint32_t(mesh.triangles.size() / 3);
  const Topology topo = build_topology(arrays);
  if (topo.closed_components.empty()) return NAN;
  double v = 0;
  for (uint32_t c : topo.closed_components) v += topo.components[c].rest_volume;
  return v;
}

}  // namespace volskin
