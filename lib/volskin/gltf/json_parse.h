// The glTF JSON parsed by volskin itself, before tinygltf sees it, with limits
// tinygltf does not have: a nesting depth (tinygltf converts `extras` by
// recursion and overflows the stack at some 20,000 levels) and numbers that fit
// a double (nlohmann's overflow exception would otherwise escape unnamed).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace volskin {

/// Deepest nesting of objects and arrays accepted: glTF itself needs 6 levels;
/// the rest is room for `extras` and extensions.
constexpr int kMaxJsonDepth = 128;

/// Parses `size` bytes at `text` (the .gltf file or the GLB JSON chunk read from
/// `path`). Throws InputError naming `path` and, where it can, the JSON path of
/// the value (e.g. "nodes[2].translation[0]"): a syntax error (with its line and
/// column, never an excerpt of the file), a number beyond a double's range, or
/// nesting deeper than kMaxJsonDepth.
nlohmann::json parse_gltf_json(const std::string& path, const char* text, size_t size);

/// A JSON path step: "key" or "[i]" appended to `path`, the key cut to 40
/// characters (keys come from the file and may be long).
std::string json_path_key(const std::string& path, const std::string& key);
std::string json_path_index(const std::string& path, size_t index);

}  // namespace volskin
