#include "formats/vat/vat_reader.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "formats/vat/exr_read.h"
#include "output/frame_reader.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

using json = nlohmann::json;

uint32_t count_field(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_number_unsigned() || j[key].get<uint64_t>() == 0 ||
      j[key].get<uint64_t>() > (uint64_t(1) << 30))
    throw InputError(file, key, "must be a whole number from 1 to 2^30");
  return uint32_t(j[key].get<uint64_t>());
}

std::string choice_field(const json& j, const char* key, const std::string& file, const char* a, const char* b) {
  if (!j.contains(key) || !j[key].is_string() || (j[key] != a && j[key] != b))
    throw InputError(file, key, std::string("must be \"") + a + "\" or \"" + b + "\"");
  return j[key].get<std::string>();
}

// A file of the folder named by vat.json's "files": a plain name, so that a
// description never points outside its folder.
std::string file_in_folder(const json& j, const char* key, const std::string& dir, const std::string& file) {
  const json* f = j.contains("files") && j["files"].is_object() && j["files"].contains(key) ? &j["files"][key] : nullptr;
  const std::string field = std::string("files.") + key;
  if (!f || !f->is_string()) throw InputError(file, field, "must name a file");
  const std::string name = f->get<std::string>();
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos)
    throw InputError(file, field, "must be a plain file name in the folder: '" + name + "'");
  return (fs::path(dir) / name).string();
}

// The layout vat.json describes, which must be the one volskin computes for
// its vertex count, frame count and (power-of-two or not) width.
VatLayout read_layout(const json& j, const std::string& file) {
  VatLayout l;
  l.vertices = count_field(j, "vertex_count", file);
  l.frames = count_field(j, "frame_count", file);
  l.width = count_field(j, "width", file);
  l.height = count_field(j, "height", file);
  l.rows_per_frame = count_field(j, "rows_per_frame", file);
  l.used_height = count_field(j, "used_height", file);
  for (bool power_of_two : {false, true}) {
    VatLayout m;
    try {
      m = make_vat_layout(l.vertices, l.frames, VatLayoutOptions{l.width, power_of_two});
    } catch (const InputError& e) {
      throw InputError(file, "frame_count", e.problem());
    }
    if (m.width == l.width && m.height == l.height && m.rows_per_frame == l.rows_per_frame &&
        m.used_height == l.used_height)
      return l;
  }
  throw InputError(file, "width", "width " + std::to_string(l.width) + ", height " + std::to_string(l.height) +
                                      " and rows_per_frame " + std::to_string(l.rows_per_frame) + " do not lay out " +
                                      std::to_string(l.vertices) + " vertices over " + std::to_string(l.frames) +
                                      " frames");
}

void check_texture(const VatBake& b, const ExrRowReader& texture, const std::string& path) {
  const ExrInfo& info = texture.info();
  if (info.width != int(b.layout.width) || info.height != int(b.layout.height))
    throw InputError(path, "", "is " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                                   ", vat.json says " + std::to_string(b.layout.width) + " x " +
                                   std::to_string(b.layout.height));
  if (info.channels != std::vector<std::string>{"A", "B", "G", "R"})
    throw InputError(path, "", "must have exactly the channels R, G, B and A");
  if ((b.precision == ExrPrecision::Half) ? !info.half : !info.float32)
    throw InputError(path, "", std::string("channels are not ") + to_string(b.precision) + ", as vat.json says");
}

// mesh.glb: rest positions, lookup UVs, triangles; every UV must land in frame 0's band.
void read_mesh(VatBake& b, const std::string& path) {
  std::vector<double> uv;
  ObjMesh mesh = read_gltf_mesh(path, &uv);
  const size_t n = mesh.positions.size() / 3;
  if (n > b.layout.vertices)
    throw InputError(path, "meshes", std::to_string(n) + " vertices, vat.json says " + std::to_string(b.layout.vertices));
  b.rest.assign(mesh.positions.begin(), mesh.positions.end());  // float32 in the file: exact
  b.lookup_uv.assign(uv.begin(), uv.end());
  b.triangles = std::move(mesh.triangles);
  for (size_t i = 0; i < n; ++i) {
    const float u = b.lookup_uv[2 * i], v = b.lookup_uv[2 * i + 1];
    const bool inside = u >= 0 && u < 1 && v >= 0 && v < 1;  // also false for NaN
    const VatTexel t = inside ? b.layout.texel_from_uv(u, v, 0) : VatTexel{};
    if (!inside || t.column >= b.layout.width || t.row >= b.layout.rows_per_frame)
      throw InputError(path, "TEXCOORD_1", "vertex " + std::to_string(i) + " looks up a texel outside frame 0's band");
  }
}

}  // namespace

// Frame k's normals from normals.exr, at the texels of the positions.
void read_vat_normals(const VatBake& b, size_t k, ObjMesh& out) {
  const VatLayout& l = b.layout;
  std::vector<float> band(l.band_texels() * 4);
  const uint32_t first_row = uint32_t(k) * l.rows_per_frame;
  b.normals->read_rows(int(first_row), int(l.rows_per_frame), band.data());
  const size_t n = b.rest.size() / 3;
  out.normals.resize(n * 3);
  for (size_t i = 0; i < n; ++i) {
    const VatTexel t = l.texel_from_uv(b.lookup_uv[2 * i], b.lookup_uv[2 * i + 1], uint32_t(k));
    const float* texel = &band[4 * (size_t(t.row - first_row) * l.width + t.column)];
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(texel[a]))
        throw InputError(b.normals_path, "", "frame " + std::to_string(k) + ": vertex " + std::to_string(i) +
                                                 "'s normal is not finite");
      out.normals[3 * i + a] = double(texel[a]);
    }
  }
}

bool is_vat_folder(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::is_regular_file(fs::path(dir) / kVatDescriptionFileName, ec);
}

VatBake open_vat_bake(const std::string& dir) {
  const std::string file = (fs::path(dir) / kVatDescriptionFileName).string();
  const json j = json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(file, "", "is not a JSON object");
  if (!j.contains("format") || j["format"] != "volskin-vat" || !j.contains("version") || j["version"] != 1)
    throw InputError(file, "format", "is not a volskin-vat version 1 description");
  VatBake b;
  b.dir = dir;
  b.layout = read_layout(j, file);
  b.encoding = choice_field(j, "encoding", file, "offset", "absolute") == "offset" ? VatEncoding::Offset
                                                                                 : VatEncoding::Absolute;
  b.precision = choice_field(j, "precision", file, "half", "float") == "half" ? ExrPrecision::Half : ExrPrecision::Float;
  b.positions_path = file_in_folder(j, "positions", dir, file);
  b.positions = std::make_shared<ExrRowReader>(b.positions_path);
  check_texture(b, *b.positions, b.positions_path);
  if (j.contains("files") && j["files"].is_object() && j["files"].contains("normals") && !j["files"]["normals"].is_null()) {
    b.normals_path = file_in_folder(j, "normals", dir, file);
    b.normals = std::make_shared<ExrRowReader>(b.normals_path);
    check_texture(b, *b.normals, b.normals_path);
  }
  read_mesh(b, file_in_folder(j, "mesh", dir, file));
  return b;
}

ObjMesh read_vat_frame(const VatBake& b, size_t k) {
  const VatLayout& l = b.layout;
  if (k >= l.frames) throw InternalError("read_vat_frame: frame " + std::to_string(k));
  std::vector<float> band(l.band_texels() * 4);
  const uint32_t first_row = uint32_t(k) * l.rows_per_frame;
  b.positions->read_rows(int(first_row), int(l.rows_per_frame), band.data());
  ObjMesh out;
  const size_t n = b.rest.size() / 3;
  out.positions.resize(n * 3);
  for (size_t i = 0; i < n; ++i) {
    const VatTexel t = l.texel_from_uv(b.lookup_uv[2 * i], b.lookup_uv[2 * i + 1], uint32_t(k));
    const float* texel = &band[4 * (size_t(t.row - first_row) * l.width + t.column)];
    if (texel[3] == 0.0f)
      throw InputError(b.positions_path, "",
                       "frame " + std::to_string(k) + ": vertex " + std::to_string(i) + " looks up texel (" +
                           std::to_string(t.column) + ", " + std::to_string(t.row) + "), which holds no vertex (A = 0)");
    for (int a = 0; a < 3; ++a)
      out.positions[3 * i + a] =
          double(b.encoding == VatEncoding::Offset ? b.rest[3 * i + a] + texel[a] : texel[a]);
  }
  out.triangles = b.triangles;
  if (b.normals) read_vat_normals(b, k, out);
  return out;
}

}  // namespace volskin
