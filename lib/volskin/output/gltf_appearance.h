// The input's appearance carried into glb frames: the materials the written
// primitives use, with their textures, samplers and images (embedded),
// renumbered from 0 in first-use order.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "output/obj_materials.h"

namespace volskin {

class GlbBuilder;
class GltfDocument;

struct Appearance {
  std::map<int, int> material_index;  // input material -> written material
  nlohmann::json materials = nlohmann::json::array(), textures = nlohmann::json::array(),
                 samplers = nlohmann::json::array(), images = nlohmann::json::array();
};

/// The `used_materials` of `input` (whose path locates external images), as
/// glTF JSON arrays (gltf/json_view.h's appearance_json, renumbered), their images appended to `bin`. A
/// texture whose image cannot be read, or that uses TEXCOORD_1 and up (only
/// TEXCOORD_0 is written), is left out of its material with a warning.
/// With `image_files`, the images are not appended to `bin`: each is a file
/// texture_<input image>.<png|jpg|webp|ktx2|bin> (added to `image_files`,
/// once) that the image's relative uri names, for the caller to write beside
/// the .glb.
Appearance carry_appearance(const GltfDocument& input, const std::set<int>& used_materials, GlbBuilder& bin,
                            std::vector<std::string>& warnings, std::vector<ObjFile>* image_files = nullptr);

/// Names of the extensions used anywhere under `j` (extras excluded).
void collect_extensions(const nlohmann::json& j, std::set<std::string>& names);

}  // namespace volskin
