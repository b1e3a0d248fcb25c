#include "gltf/diagnose.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

uint32_t u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as is every machine volskin targets
}

// Percent-decoding of a relative URI (glTF URIs are RFC 3986).
std::string decode_uri(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace

void check_glb_container(const std::string& path, const std::string& b) {
  const size_t size = b.size();
  if (size < 12) throw InputError(path, "GLB header", "truncated GLB: " + std::to_string(size) + " bytes, the header alone needs 12");
  if (u32(b, 4) != 2) throw InputError(path, "GLB header", "version " + std::to_string(u32(b, 4)) + " is not 2");
  const uint32_t length = u32(b, 8);
  if (length > size)
    throw InputError(path, "GLB header", "truncated GLB: the header declares " + std::to_string(length) +
                                             " bytes but the file has " + std::to_string(size));
  if (length < 20) throw InputError(path, "GLB header", "truncated GLB: no room for the JSON chunk");
  size_t at = 12;
  for (int chunk = 0; at < length; ++chunk) {
    const std::string field = "GLB chunk " + std::to_string(chunk);
    if (length - at < 8) throw InputError(path, field, "truncated GLB: incomplete chunk header");
    const uint32_t chunk_length = u32(b, at), type = u32(b, at + 4);
    if (chunk_length > length - at - 8)
      throw InputError(path, field, "truncated GLB: chunk of " + std::to_string(chunk_length) + " bytes runs past the end (" +
                                        std::to_string(length - at - 8) + " left)");
    if (chunk == 0 && type != 0x4E4F534Au) throw InputError(path, field, "the first chunk must be JSON");
    at += 8 + size_t(chunk_length);
  }
}

void explain_load_failure(const std::string& path, const std::string& json) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const auto at = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    throw InputError(path, "JSON", "syntax error: " + (at == std::string::npos ? what : what.substr(at + 2)));
  }
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return;
  const fs::path base = fs::path(path).parent_path();
  const auto& buffers = doc["buffers"];
  for (size_t i = 0; i < buffers.size(); ++i) {
    const auto& buf = buffers[i];
    if (!buf.is_object() || !buf.contains("uri") || !buf["uri"].is_string()) continue;
    const std::string uri = buf["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::string field = "buffers[" + std::to_string(i) + "]";
    const fs::path file = base / decode_uri(uri);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw InputError(path, field + ".uri", "'" + uri + "' not found (looked for " + file.string() + ")");
    const auto have = fs::file_size(file, ec);
    if (buf.contains("byteLength") && buf["byteLength"].is_number_unsigned()) {
      const uint64_t need = buf["byteLength"].get<uint64_t>();
      if (!ec && have < need)
        throw InputError(path, field, "file '" + uri + "' has " + std::to_string(have) + " bytes but byteLength is " +
                                          std::to_string(need));
    }
  }
}

}  // namespace volskin
