// The encoded bytes behind a glTF image, for embedding in a self-contained
// .glb. volskin's loader never decodes images, and tinygltf keeps neither the
// bytes nor the uri of a data: URI image it hands to a decoder, so they are
// read here from where the input put them.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace volskin {

class GltfDocument;

struct ImageBytes {
  std::string bytes;      // the encoded file (PNG, JPEG, ...), not pixels
  std::string mime_type;  // from the bytes' signature, else as declared, else from the file name
};

/// Reads the images of one document. A data: URI image's URI comes from the
/// loader's own parse (the document keeps the images' uris); only a model
/// read without them has the input's JSON parsed again, once.
class ImageReader {
public:
  /// `doc` (its model and path) must outlive the reader.
  explicit ImageReader(const GltfDocument& doc);
  ~ImageReader();

  /// Image `index` from its bufferView, its data: URI or the file its uri names
  /// (percent-decoded, relative to the input's folder). Returns false with
  /// `problem` set (e.g. "cannot read tex.png") when it cannot.
  bool read(size_t index, ImageBytes& out, std::string& problem);

  /// read(), and a known format (PNG, JPEG, WebP, KTX2 by signature or as
  /// declared): what a .glb can embed. `problem` says why not.
  bool read_for_embedding(size_t index, ImageBytes& out, std::string& problem);

  /// The image's uri as the input file spells it: model.images[index].uri, or
  /// for a data: URI image, the data: URI from the input's JSON. Empty when the
  /// image lives in a bufferView.
  std::string source_uri(size_t index);

private:
  const tinygltf::Model& model_;
  std::string input_path_;
  const std::vector<std::string>& uris_;  // images[].uri as the file spells them, kept by the loader, or empty
  struct Json;
  std::unique_ptr<Json> json_;  // the input's images[], parsed on first need
};

/// "image/png", "image/jpeg", "image/webp" or "image/ktx2" from the file's
/// signature; empty when it is none of those.
std::string sniff_image_mime_type(const std::string& bytes);

}  // namespace volskin
