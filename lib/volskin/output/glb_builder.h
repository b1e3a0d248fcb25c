// The binary side of every .glb volskin writes: one BIN chunk of aligned
// bufferViews (the input's images embedded through one path), and the GLB
// container around a JSON text. The glb frame sequence writes its own JSON;
// the rig output has gltf/document_edit serialise the input's document with
// its additions, over the same BIN layout.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace volskin {

struct ImageBytes;

class GlbBuilder {
public:
  struct View {
    size_t offset = 0, length = 0;
    int target = 0;  // 34962 ARRAY_BUFFER, 34963 ELEMENT_ARRAY_BUFFER, 0: none
    int stride = 0;  // byteStride, 0: none
  };

  /// Appends `n` bytes (zeros when `data` is null) at the next multiple of
  /// `align`; returns their offset in the BIN chunk.
  size_t append(const void* data, size_t n, size_t align = 4);
  /// append() and a bufferView over the bytes; returns the view's index.
  int add_view(const void* data, size_t n, int target = 0, int stride = 0, size_t align = 4);
  /// An embedded image: its encoded bytes as a view.
  int add_image(const ImageBytes& image);
  /// Pads the BIN chunk to a multiple of 4 (GLB requires it).
  void pad();

  std::string& bin() { return bin_; }
  const std::string& bin() const { return bin_; }
  const std::vector<View>& views() const { return views_; }

  /// The .glb bytes: 12-byte header, the JSON chunk (padded with spaces),
  /// then the BIN chunk (padded with zeros) when `bin` is not empty.
  static std::string container(const std::string& json, const std::string& bin);

private:
  std::string bin_;
  std::vector<View> views_;
};

}  // namespace volskin
