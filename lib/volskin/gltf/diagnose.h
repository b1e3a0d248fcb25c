// Turning tinygltf's refusals into messages that name the glTF field: GLB
// structure, external buffer files. Only runs on files that failed or are about
// to be parsed, never per frame.
#pragma once

#include <string>

namespace volskin {

/// Checks the GLB container (header, chunk lengths) of `bytes` read from
/// `path`. Throws InputError ("GLB header", "truncated ...") on a bad container.
void check_glb_container(const std::string& path, const std::string& bytes);

/// Looks for the reason tinygltf could not load `path` (whose JSON is `json`):
/// a JSON syntax error, or buffers whose external file is missing or shorter
/// than byteLength. Throws InputError naming the field when it finds one;
/// returns otherwise.
void explain_load_failure(const std::string& path, const std::string& json);

}  // namespace volskin
