// The parsed input file, kept for the writers that carry it over (glb frames
// take its materials and images, the rig output all of it). A Character built
// by load_character() holds one (Character::document).
#pragma once

#include <tiny_gltf.h>

#include <string>

namespace volskin {

class GltfDocument {
public:
  std::string path;       // as given: names the file in messages, locates external images
  tinygltf::Model model;  // buffers loaded, images not decoded
};

}  // namespace volskin
