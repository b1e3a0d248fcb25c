// gltf/-private: the parser's model behind GltfDocument and DocumentEdit. Only gltf/ and the
// tests include this header; everything else asks GltfDocument.
#pragma once

#include <tiny_gltf.h>

#include "gltf/document.h"
#include "gltf/document_edit.h"

namespace volskin {

struct GltfDocument::Impl {
  tinygltf::Model model;  // buffers loaded, images not decoded
  // Per image, its uri as the file spells it, from volskin's own parse
  // (tinygltf keeps no data: URI); empty when the model was read without
  // them (ImageReader then parses the file's images[] itself).
  std::vector<std::string> image_uris;
};

struct DocumentEdit::Impl {
  tinygltf::Model m;  // the input's, edited
};

/// The facts of a parsed channel and sampler (document.cpp, document_edit.cpp).
ChannelFacts channel_facts(const tinygltf::AnimationChannel& c);
SamplerFacts sampler_facts(const tinygltf::AnimationSampler& s);

inline const tinygltf::Model& model_of(const GltfDocument& d) { return d.impl().model; }
inline tinygltf::Model& model_of(GltfDocument& d) { return d.impl().model; }

}  // namespace volskin
