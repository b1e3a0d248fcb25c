#include "gltf/images.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cctype>
#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "gltf/model.h"
#include "volskin/errors.h"

namespace volskin {

struct ImageReader::Json {
  nlohmann::json images;  // the input's "images" array, or null
};

namespace {

std::string percent_decode(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += char(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string base64_decode(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;  // '=', whitespace and anything else are skipped
  };
  std::string out;
  out.reserve(s.size() / 4 * 3);
  uint32_t bits = 0;
  int count = 0;
  for (char c : s) {
    const int v = value(c);
    if (v < 0) continue;
    bits = (bits << 6) | uint32_t(v);
    if (++count == 4) {
      out += char((bits >> 16) & 0xff);
      out += char((bits >> 8) & 0xff);
      out += char(bits & 0xff);
      bits = 0;
      count = 0;
    }
  }
  if (count == 3) {
    out += char((bits >> 10) & 0xff);
    out += char((bits >> 2) & 0xff);
  } else if (count == 2) {
    out += char((bits >> 4) & 0xff);
  }
  return out;
}

std::string mime_from_name(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ktx2") return "image/ktx2";
  return "";
}

// data:[<media type>][;base64],<data>
bool decode_data_uri(const std::string& uri, ImageBytes& out, std::string& problem) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) {
    problem = "malformed data: URI (no comma)";
    return false;
  }
  const std::string header = uri.substr(5, comma - 5);
  const std::string payload = uri.substr(comma + 1);
  const size_t semi = header.find(';');
  const std::string declared = header.substr(0, semi);
  if (header.size() >= 7 && header.compare(header.size() - 7, 7, ";base64") == 0) {
    out.bytes = base64_decode(payload);
  } else {
    out.bytes = percent_decode(payload);
  }
  if (out.bytes.empty()) {
    problem = "empty data: URI";
    return false;
  }
  out.mime_type = sniff_image_mime_type(out.bytes);
  if (out.mime_type.empty()) out.mime_type = declared;
  return true;
}

// Is `file` (through any links) in the folder of `input` or below it?
bool inside_input_folder(const std::string& input, const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  if (file.string().find('\0') != std::string::npos) return false;
  const fs::path parent = fs::path(input).parent_path();
  return strictly_under(parent.empty() ? fs::path(".") : parent, file);
}

}  // namespace

std::string sniff_image_mime_type(const std::string& b) {
  auto starts = [&](const char* sig, size_t n, size_t at = 0) {
    return b.size() >= at + n && std::memcmp(b.data() + at, sig, n) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "image/png";
  if (starts("\xff\xd8\xff", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xabKTX 20\xbb\r\n\x1a\n", 12)) return "image/ktx2";
  return "";
}

ImageReader::ImageReader(const GltfDocument& doc)
    : model_(model_of(doc)), input_path_(doc.path), uris_(doc.impl().image_uris) {}

ImageReader::~ImageReader() = default;

std::string ImageReader::source_uri(size_t index) {
  const tinygltf::Image& image = model_.images.at(index);
  if (image.bufferView >= 0) return "";
  if (!image.uri.empty()) return image.uri;
  // tinygltf decoded a data: URI for the (no-op) image loader and kept nothing.
  if (!uris_.empty()) return index < uris_.size() ? uris_[index] : "";
  if (!json_) {
    json_ = std::make_unique<Json>();
    const std::string bytes = read_file(input_path_);
    std::string text = bytes;
    uint32_t json_length = 0;
    if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
      std::memcpy(&json_length, bytes.data() + 12, 4);
      text = bytes.substr(20, json_length);
    }
    nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_object() && doc.contains("images")) json_->images = std::move(doc["images"]);
  }
  const nlohmann::json& images = json_->images;
  if (images.is_array() && index < images.size() && images[index].is_object()) {
    const auto it = images[index].find("uri");
    if (it != images[index].end() && it->is_string()) return it->get<std::string>();
  }
  return "";
}

bool ImageReader::read(size_t index, ImageBytes& out, std::string& problem) {
  out = ImageBytes();
  problem.clear();
  if (index >= model_.images.size()) {
    problem = "image " + std::to_string(index) + " does not exist";
    return false;
  }
  const tinygltf::Image& image = model_.images[index];
  if (image.bufferView >= 0) {
    if (size_t(image.bufferView) >= model_.bufferViews.size()) {
      problem = "bufferView " + std::to_string(image.bufferView) + " does not exist";
      return false;
    }
    const tinygltf::BufferView& view = model_.bufferViews[size_t(image.bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size() ||
        view.byteOffset > model_.buffers[size_t(view.buffer)].data.size() ||
        view.byteLength > model_.buffers[size_t(view.buffer)].data.size() - view.byteOffset) {
      problem = "bufferView " + std::to_string(image.bufferView) + " is out of range";
      return false;
    }
    const auto& data = model_.buffers[size_t(view.buffer)].data;
    out.bytes.assign(reinterpret_cast<const char*>(data.data()) + view.byteOffset, view.byteLength);
    out.mime_type = sniff_image_mime_type(out.bytes);
    if (out.mime_type.empty()) out.mime_type = image.mimeType;
    return true;
  }
  std::string uri;
  try {
    uri = source_uri(index);
  } catch (const InputError& e) {
    problem = e.what();
    return false;
  }
  if (uri.empty()) {
    problem = "has neither a bufferView nor a uri";
    return false;
  }
  if (uri.rfind("data:", 0) == 0) return decode_data_uri(uri, out, problem);
  const std::string name = percent_decode(uri);
  const std::filesystem::path file = std::filesystem::path(input_path_).parent_path() / name;
  if (!inside_input_folder(input_path_, file)) {
    problem = "images[" + std::to_string(index) + "]: its uri names a file outside the input's folder, left out";
    return false;
  }
  try {
    out.bytes = read_file(file.string());
  } catch (const InputError&) {
    problem = "cannot read " + file.string();
    return false;
  }
  if (out.bytes.empty()) {
    problem = file.string() + " is empty";
    return false;
  }
  out.mime_type = sniff_image_mime_type(out.bytes);
  if (out.mime_type.empty()) out.mime_type = !image.mimeType.empty() ? image.mimeType : mime_from_name(name);
  return true;
}

bool ImageReader::read_for_embedding(size_t index, ImageBytes& out, std::string& problem) {
  if (!read(index, out, problem)) return false;
  if (!out.mime_type.empty()) return true;
  problem = "unknown image format";
  return false;
}

}  // namespace volskin
