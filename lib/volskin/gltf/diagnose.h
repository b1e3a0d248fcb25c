// What tinygltf would read besides the JSON, checked before it reads it: the
// GLB container, and where every buffer and image comes from (the BIN chunk, a
// data: URI, a file next to the input). Only runs once per file, never per
// frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace volskin {

/// Checks the 12-byte GLB header `head` of a file of `file_size` bytes: version
/// 2, a declared length within the file. Throws InputError ("GLB header").
void check_glb_header(const std::string& path, const std::string& head, uint64_t file_size);

/// Checks the GLB container (header, chunk lengths, chunk types as tinygltf
/// accepts them) of `bytes` read from `path`. Sets `json_at`/`json_size` to the
/// JSON chunk and `bin_size` to the BIN chunk's length (0 without one). Throws
/// InputError ("GLB header", "GLB chunk 1", "truncated ...").
void check_glb_container(const std::string& path, const std::string& bytes, size_t& json_at, size_t& json_size,
                         size_t& bin_size);

/// Checks the sources of the buffers and images of `doc` (the structure
/// already checked, see check_gltf_structure), the JSON of `path`; `binary`:
/// a GLB whose BIN chunk has `bin_size` bytes. A buffer without a uri must be
/// buffers[0] of a GLB and fit its BIN chunk; a data: URI must be base64 with a
/// media type tinygltf decodes, of exactly byteLength bytes; a file must be a
/// regular file next to `path`, of exactly byteLength bytes, at most
/// kMaxInputFileBytes. Image files that are missing are left to the loader's
/// warning; an image uri naming a directory, FIFO or device is refused. Throws
/// InputError naming the field; echoed uris are cut to 80 characters.
void check_sources(const std::string& path, const nlohmann::json& doc, bool binary, size_t bin_size);

/// What tinygltf makes of a relative uri: percent-decoded, '+' read as a
/// space (as tinygltf does), joined to `base` with '/'.
std::string resolve_uri(const std::string& base, const std::string& uri);

}  // namespace volskin
