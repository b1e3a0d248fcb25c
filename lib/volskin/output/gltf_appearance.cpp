#include "output/gltf_appearance.h"

#include "core/strings.h"
#include "gltf/document.h"
#include "gltf/images.h"
#include "gltf/json_view.h"
#include "output/glb_builder.h"

namespace volskin {
namespace {

using json = nlohmann::json;

// Calls f(info) for every textureInfo under `j`. By glTF convention those are
// the members named "...Texture" (baseColorTexture, normalTexture and those of
// the KHR_materials_* extensions) holding an integer "index". f returns false
// to drop the reference.
template <class F>
void for_each_texture_info(json& j, F& f) {
  if (j.is_array()) {
    for (auto& e : j) for_each_texture_info(e, f);
    return;
  }
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end();) {
    if (it.key() == "extras") {
      ++it;
      continue;
    }
    const bool info = it.key().size() > 7 && ends_with(it.key(), "Texture") && it->is_object() && it->contains("index") &&
                      (*it)["index"].is_number_integer();
    if (info && !f(it.key(), *it)) {
      it = j.erase(it);
      continue;
    }
    if (!info) for_each_texture_info(*it, f);
    ++it;
  }
}

// Image indices a texture uses: its "source" and the "source" of each of its
// extensions (KHR_texture_basisu, EXT_texture_webp, ...).
std::vector<json*> image_references(json& texture) {
  std::vector<json*> refs;
  if (texture.contains("source") && texture["source"].is_number_integer()) refs.push_back(&texture["source"]);
  if (texture.contains("extensions") && texture["extensions"].is_object())
    for (auto& ext : texture["extensions"])
      if (ext.is_object() && ext.contains("source") && ext["source"].is_number_integer())
        refs.push_back(&ext["source"]);
  return refs;
}

// First-use numbering of the objects carried over.
struct Renumber {
  std::map<int, int> to_new;
  std::vector<int> order;  // old indices by new index
  int operator()(int old) {
    auto it = to_new.find(old);
    if (it != to_new.end()) return it->second;
    to_new[old] = int(order.size());
    order.push_back(old);
    return int(order.size()) - 1;
  }
};

// The images each texture needs, read once (an image shared by several
// textures is embedded once).
class TextureImages {
public:
  TextureImages(const GltfDocument& input, json& textures) : input_(input), reader_(input), textures_(textures) {}

  /// True when every image of texture `t` can be embedded; else `why` says why not.
  bool usable(int t, std::string& why) {
    if (t < 0 || size_t(t) >= input_.texture_count() || !textures_.is_array()) {
      why = "texture " + std::to_string(t) + " does not exist";
      return false;
    }
    for (json* ref : image_references(textures_[size_t(t)])) {
      const int i = ref->get<int>();
      if (!image_ok(i)) {
        why = "image " + std::to_string(i) + ": " + problem_[i];
        return false;
      }
    }
    return true;
  }
  const ImageBytes& bytes(int i) const { return bytes_.at(i); }

private:
  bool image_ok(int i) {
    if (bytes_.count(i)) return true;
    if (problem_.count(i)) return false;
    ImageBytes b;
    std::string problem;
    if (i < 0 || !reader_.read_for_embedding(size_t(i), b, problem)) {
      problem_[i] = i < 0 ? "no such image" : problem;
      return false;
    }
    bytes_[i] = std::move(b);
    return true;
  }

  const GltfDocument& input_;
  ImageReader reader_;
  json& textures_;
  std::map<int, ImageBytes> bytes_;
  std::map<int, std::string> problem_;
};

}  // namespace

void collect_extensions(const json& j, std::set<std::string>& names) {
  if (j.is_array()) {
    for (const auto& e : j) collect_extensions(e, names);
    return;
  }
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "extras") continue;
    if (it.key() == "extensions" && it->is_object())
      for (auto e = it->begin(); e != it->end(); ++e) names.insert(e.key());
    collect_extensions(*it, names);
  }
}

Appearance carry_appearance(const GltfDocument& input, const std::set<int>& used_materials, GlbBuilder& bin,
                            std::vector<std::string>& warnings, std::vector<ObjFile>* image_files) {
  Appearance out;
  if (used_materials.empty()) return out;
  json all = appearance_json(input);
  TextureImages available(input, all["textures"]);

  Renumber textures, samplers, images;
  for (int m : used_materials) {
    out.material_index[m] = int(out.materials.size());
    json mj = all["materials"][size_t(m)];
    auto visit = [&](const std::string& key, json& info) {
      const int t = info["index"].get<int>();
      const std::string where = "materials[" + std::to_string(m) + "]." + key;
      if (info.value("texCoord", 0) != 0) {
        warnings.push_back("glb frames: " + where + " left out: it uses TEXCOORD_" +
                           std::to_string(info.value("texCoord", 0)) + ", only TEXCOORD_0 is written");
        return false;
      }
      std::string why;
      if (!available.usable(t, why)) {
        warnings.push_back("glb frames: " + where + " left out: " + why);
        return false;
      }
      info["index"] = textures(t);
      return true;
    };
    for_each_texture_info(mj, visit);
    out.materials.push_back(std::move(mj));
  }
  for (int t : textures.order) {
    json tj = all["textures"][size_t(t)];
    if (tj.contains("sampler") && tj["sampler"].is_number_integer()) {
      const int s = tj["sampler"].get<int>();
      if (s >= 0 && size_t(s) < input.sampler_count())
        tj["sampler"] = samplers(s);
      else tj.erase("sampler");
    }
    for (json* ref : image_references(tj)) *ref = images(ref->get<int>());
    out.textures.push_back(std::move(tj));
  }
  for (int s : samplers.order) out.samplers.push_back(all["samplers"][size_t(s)]);
  for (int i : images.order) {
    const ImageBytes& b = available.bytes(i);
    json ij = all["images"][size_t(i)];
    ij.erase("uri");
    if (image_files) {
      ij.erase("bufferView");
      ij["uri"] = "texture_" + std::to_string(i) + "." + image_extension(b.mime_type);
      image_files->push_back({ij["uri"].get<std::string>(), b.bytes});
    } else {
      ij["bufferView"] = bin.add_image(b);
    }
    ij["mimeType"] = b.mime_type;
    out.images.push_back(std::move(ij));
  }
  return out;
}

}  // namespace volskin
