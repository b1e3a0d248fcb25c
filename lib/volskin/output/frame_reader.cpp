#include "output/frame_reader.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "core/strings.h"
#include "gltf/document.h"
#include "gltf/reader.h"
#include "gltf/static_mesh.h"
#include "volskin/errors.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;

namespace volskin {

ObjMesh frame_from_document(const GltfDocument& doc, std::vector<double>* texcoord1) {
  StaticMesh s = read_static_mesh(doc, texcoord1 != nullptr);
  ObjMesh out;
  out.positions = std::move(s.positions);
  out.triangles = std::move(s.triangles);
  if (texcoord1) texcoord1->insert(texcoord1->end(), s.texcoord1.begin(), s.texcoord1.end());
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
  return frame_from_document(*read_gltf_document(path), texcoord1);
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
