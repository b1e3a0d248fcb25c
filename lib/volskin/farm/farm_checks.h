// What a farm's files may name: folders under the plan's folder.
#pragma once

#include <filesystem>
#include <string>

#include "volskin/bake.h"

namespace volskin {

/// "" when `folder` (a manifest's "folder", relative to `root`) may be baked
/// into: relative, no NUL byte, at most 1024 characters, resolving (through
/// the links that exist) strictly under `root`. Else the problem.
std::string farm_folder_problem(const std::filesystem::path& root, const std::string& folder);

}  // namespace volskin
