#include "output/obj_materials.h"

#include <filesystem>
#include <map>
#include <set>

#include "core/file_util.h"
#include "core/float_format.h"
#include "gltf/document.h"
#include "gltf/images.h"

namespace volskin {

const char* image_extension(const std::string& mime) {
  if (mime == "image/png") return "png";
  if (mime == "image/jpeg") return "jpg";
  if (mime == "image/webp") return "webp";
  if (mime == "image/ktx2") return "ktx2";
  return "bin";
}

namespace {

// MTL names are single tokens: white space and control characters become '_'.
std::string mtl_name(const std::string& name, int index, std::set<std::string>& used) {
  std::string s;
  for (char c : name) s += (unsigned char)c <= ' ' ? '_' : c;
  if (s.empty()) s = "material_" + std::to_string(index);
  std::string unique = s;
  for (int n = 2; used.count(unique); ++n) unique = s + "_" + std::to_string(n);
  used.insert(unique);
  return unique;
}

// The file of image `i` ("" when it cannot be read), added to `files` once.
class TextureFiles {
public:
  TextureFiles(const GltfDocument& doc, std::vector<ObjFile>& files) : reader_(doc), files_(files) {}
  std::string file(int i, std::string& problem) {
    if (const auto it = names_.find(i); it != names_.end()) return it->second;
    ImageBytes b;
    if (!reader_.read(size_t(i), b, problem)) return names_[i] = "";
    b.mime_type = sniff_image_mime_type(b.bytes);  // an image by its signature, whatever it declares
    if (b.mime_type.empty()) {
      problem = "images[" + std::to_string(i) + "] is not a PNG, JPEG, WebP or KTX2 image (by its signature), left out";
      return names_[i] = "";
    }
    const std::string name = "texture_" + std::to_string(i) + "." + image_extension(b.mime_type);
    files_.push_back({name, std::move(b.bytes)});
    return names_[i] = name;
  }

private:
  ImageReader reader_;
  std::vector<ObjFile>& files_;
  std::map<int, std::string> names_;
};

void append_material(const GltfDocument& doc, int m, const std::string& name, TextureFiles& textures, std::string& mtl,
                     std::vector<std::string>& warnings) {
  const MaterialFacts material = doc.material(m);
  const std::vector<double>& c = material.base_color;
  mtl += "newmtl " + name + "\nKd";
  for (size_t k = 0; k < 3; ++k) {
    mtl += ' ';
    append_double(mtl, k < c.size() ? c[k] : 1.0);
  }
  mtl += '\n';
  if (c.size() == 4 && c[3] < 1) {
    mtl += "d ";
    append_double(mtl, c[3]);
    mtl += '\n';
  }
  if (!material.has_base_texture) return;
  std::string problem = "no such texture";
  const std::string file = material.base_image >= 0 ? textures.file(material.base_image, problem) : "";
  if (file.empty())
    warnings.push_back("obj frames: materials[" + std::to_string(m) + "] '" + name + "' has no map_Kd: " + problem);
  else
    mtl += "map_Kd " + file + "\n";
}

}  // namespace

ObjMaterials make_obj_materials(const Character& ch, std::vector<std::string>& warnings) {
  ObjMaterials out;
  out.usemtl.assign(ch.primitives.size(), "");
  if (!ch.document) return out;
  const GltfDocument& doc = *ch.document;
  std::map<int, std::string> names;  // glTF material -> MTL name, in first-use order of the primitives
  std::vector<int> order;
  std::set<std::string> used;
  for (size_t p = 0; p < ch.primitives.size(); ++p) {
    const PrimitiveRange& r = ch.primitives[p];
    const int m = doc.primitive_material(r.mesh, r.primitive);
    if (m < 0) continue;
    if (!names.count(m)) {
      names[m] = mtl_name(doc.material(m).name, m, used);
      order.push_back(m);
    }
    out.usemtl[p] = names[m];
  }
  if (order.empty()) return out;
  TextureFiles textures(*ch.document, out.files);
  std::string mtl = "# volskin: base colour of the glTF materials (OBJ has no PBR)\n";
  for (int m : order) append_material(doc, m, names[m], textures, mtl, warnings);
  out.mtllib = "materials.mtl";
  out.files.insert(out.files.begin(), ObjFile{out.mtllib, std::move(mtl)});
  return out;
}

void write_obj_material_files(const ObjMaterials& m, const std::string& dir) {
  for (const ObjFile& f : m.files) write_file_atomic((std::filesystem::path(dir) / f.name).string(), f.bytes);
}

}  // namespace volskin
