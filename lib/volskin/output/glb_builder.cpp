#include "output/glb_builder.h"

#include <cstdint>
#include <cstring>

#include "gltf/images.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "GLB is little-endian and written from memory as it is");

namespace volskin {

size_t GlbBuilder::append(const void* data, size_t n, size_t align) {
  bin_.resize((bin_.size() + align - 1) / align * align, '\0');
  const size_t at = bin_.size();
  if (data) bin_.append(static_cast<const char*>(data), n);
  else bin_.resize(at + n, '\0');
  return at;
}

int GlbBuilder::add_view(const void* data, size_t n, int target, int stride, size_t align) {
  View v;
  v.offset = append(data, n, align);
  v.length = n;
  v.target = target;
  v.stride = stride;
  views_.push_back(v);
  return int(views_.size()) - 1;
}

int GlbBuilder::add_image(const ImageBytes& image) {
  return add_view(image.bytes.data(), image.bytes.size());
}

void GlbBuilder::pad() { bin_.resize((bin_.size() + 3) & ~size_t(3), '\0'); }

std::string GlbBuilder::container(const std::string& json, const std::string& bin) {
  const size_t json_padded = (json.size() + 3) & ~size_t(3), bin_padded = (bin.size() + 3) & ~size_t(3);
  std::string out;
  out.reserve(28 + json_padded + bin_padded);
  auto put32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  put32(2);
  put32(uint32_t(12 + 8 + json_padded + (bin.empty() ? 0 : 8 + bin_padded)));
  put32(uint32_t(json_padded));
  put32(0x4E4F534Au);  // JSON
  out += json;
  out.append(json_padded - json.size(), ' ');
  if (!bin.empty()) {
    put32(uint32_t(bin_padded));
    put32(0x004E4942u);  // BIN
    out += bin;
    out.append(bin_padded - bin.size(), '\0');
  }
  return out;
}

}  // namespace volskin
