#include "gltf/diagnose.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

using json = nlohmann::json;

uint32_t u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as is every machine volskin targets
}

// A uri as it may appear in a message: quoted, at most 80 characters.
std::string shown(const std::string& uri) {
  return "'" + (uri.size() > 80 ? uri.substr(0, 77) + "..." : uri) + "'";
}

// The media types tinygltf decodes from base64 data: URIs (anything else
// starting with "data:" it would look for as a file).
const char* const kDataPrefixes[] = {"data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,",
                                     "data:image/jpeg;base64,", "data:image/png;base64,", "data:image/bmp;base64,",
                                     "data:image/gif;base64,", "data:text/plain;base64,"};

// The bytes tinygltf's base64 decoder makes of a data: URI with a known prefix
// (it stops at the first '=' or character outside the alphabet), or -1 for an
// unknown prefix.
int64_t data_uri_bytes(const std::string& uri) {
  for (const char* prefix : kDataPrefixes) {
    const size_t n = std::strlen(prefix);
    if (uri.compare(0, n, prefix) != 0) continue;
    size_t chars = 0;
    for (size_t i = n; i < uri.size(); ++i, ++chars) {
      const unsigned char c = uint8_t(uri[i]);
      if (!(std::isalnum(c) || c == '+' || c == '/')) break;
    }
    return int64_t(chars / 4 * 3 + (chars % 4 ? chars % 4 - 1 : 0));
  }
  return -1;
}

std::string data_uri_problem(const std::string& uri) {
  return "data URI " + shown(uri) + " is not base64 with a media type volskin reads (e.g. "
         "data:application/octet-stream;base64,...)";
}

void check_buffer(const std::string& path, const json& buf, size_t i, bool binary, size_t bin_size) {
  const std::string field = "buffers[" + std::to_string(i) + "]";
  const uint64_t need = buf["byteLength"].get<uint64_t>();
  if (!buf.contains("uri")) {
    if (!binary) throw InputError(path, field + ".uri", "is missing (a .gltf buffer needs a uri)");
    if (i != 0) throw InputError(path, field + ".uri", "is missing (only buffers[0] of a GLB may use the BIN chunk)");
    if (bin_size == 0) throw InputError(path, field, "refers to the GLB's BIN chunk, but the file has none");
    if (need > bin_size)
      throw InputError(path, field + ".byteLength", std::to_string(need) + " is more than the BIN chunk's " +
                                                        std::to_string(bin_size) + " bytes");
    return;
  }
  const std::string uri = buf["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) {
    const int64_t have = data_uri_bytes(uri);
    if (have < 0) throw InputError(path, field + ".uri", data_uri_problem(uri));
    if (uint64_t(have) != need)
      throw InputError(path, field, "its data URI holds " + std::to_string(have) + " bytes but byteLength is " +
                                        std::to_string(need) + " (they must be equal)");
    return;
  }
  if (uri.empty()) throw InputError(path, field + ".uri", "is empty");
  const std::string file = resolve_uri(std::filesystem::path(path).parent_path().string(), uri);
  uint64_t have = 0;
  const std::string problem = input_file_problem(file, have);
  if (problem == "does not exist")
    throw InputError(path, field + ".uri", shown(uri) + " not found (looked for " + shown(file) + ")");
  if (!problem.empty()) throw InputError(path, field + ".uri", shown(uri) + " " + problem);
  if (have != need)
    throw InputError(path, field, "file " + shown(uri) + " has " + std::to_string(have) + " bytes but byteLength is " +
                                      std::to_string(need) + (have < need ? "" : " (tinygltf needs them equal)"));
}

// Images are not decoded and a missing image file is only a warning, but
// tinygltf reads every image file it finds, and fails on a data: URI it
// cannot decode.
void check_image(const std::string& path, const json& img, size_t i) {
  if (!img.contains("uri")) return;
  const std::string field = "images[" + std::to_string(i) + "].uri";
  const std::string uri = img["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) {
    if (data_uri_bytes(uri) == 0) throw InputError(path, field, "data URI " + shown(uri) + " holds no bytes");
    return;  // an unknown data: prefix is a missing file to tinygltf: a warning
  }
  uint64_t size = 0;
  const std::string problem = input_file_problem(resolve_uri(std::filesystem::path(path).parent_path().string(), uri), size);
  if (!problem.empty() && problem != "does not exist") throw InputError(path, field, shown(uri) + " " + problem);
}

}  // namespace

std::string resolve_uri(const std::string& base, const std::string& uri) {
  std::string name;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      name += ' ';
    } else if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) &&
               std::isxdigit(uint8_t(uri[i + 2]))) {
      name += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      name += uri[i];
    }
  }
  if (base.empty()) return name;
  return base.back() == '/' ? base + name : base + "/" + name;
}

void check_glb_header(const std::string& path, const std::string& b, uint64_t size) {
  if (b.size() < 12) throw InputError(path, "GLB header", "truncated GLB: " + std::to_string(size) + " bytes, the header alone needs 12");
  if (u32(b, 4) != 2) throw InputError(path, "GLB header", "version " + std::to_string(u32(b, 4)) + " is not 2");
  const uint32_t length = u32(b, 8);
  if (length > size)
    throw InputError(path, "GLB header", "truncated GLB: the header declares " + std::to_string(length) +
                                             " bytes but the file has " + std::to_string(size));
  if (length < 20) throw InputError(path, "GLB header", "truncated GLB: no room for the JSON chunk");
}

void check_glb_container(const std::string& path, const std::string& b, size_t& json_at, size_t& json_size,
                         size_t& bin_size) {
  check_glb_header(path, b, b.size());
  const uint32_t length = u32(b, 8);
  bin_size = 0;
  size_t at = 12;
  for (int chunk = 0; at < length; ++chunk) {
    const std::string field = "GLB chunk " + std::to_string(chunk);
    if (length - at < 8) throw InputError(path, field, "truncated GLB: incomplete chunk header");
    const uint32_t chunk_length = u32(b, at), type = u32(b, at + 4);
    if (chunk_length > length - at - 8)
      throw InputError(path, field, "truncated GLB: chunk of " + std::to_string(chunk_length) + " bytes runs past the end (" +
                                        std::to_string(length - at - 8) + " left)");
    if (chunk == 0 && type != 0x4E4F534Au) throw InputError(path, field, "the first chunk must be JSON");
    if (chunk == 0 && chunk_length == 0) throw InputError(path, field, "the JSON chunk is empty");
    if (chunk == 0) json_at = at + 8, json_size = chunk_length;
    // tinygltf reads a second chunk only as BIN, padded to 4 bytes.
    if (chunk == 1 && type != 0x004E4942u) throw InputError(path, field, "the second chunk must be BIN");
    if (chunk == 1 && (chunk_length == 0 || chunk_length % 4))
      throw InputError(path, field, "the BIN chunk's length " + std::to_string(chunk_length) +
                                        " is not a positive multiple of 4");
    if (chunk == 1) bin_size = chunk_length;
    at += 8 + size_t(chunk_length);
  }
}

void check_sources(const std::string& path, const json& doc, bool binary, size_t bin_size) {
  if (doc.contains("buffers"))
    for (size_t i = 0; i < doc["buffers"].size(); ++i) check_buffer(path, doc["buffers"][i], i, binary, bin_size);
  if (doc.contains("images"))
    for (size_t i = 0; i < doc["images"].size(); ++i) check_image(path, doc["images"][i], i);
}

}  // namespace volskin
