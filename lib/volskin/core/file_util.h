// Output files appear whole or not at all: written to a temporary name in the
// same folder, then renamed.
#pragma once

#include <string>

namespace volskin {

/// Writes `data` to `path` through a temporary file in the same folder and a
/// rename. Throws OutputError naming the path (unwritable folder, full disk).
void write_file_atomic(const std::string& path, const std::string& data);

/// Reads a whole file. Throws InputError naming the path.
std::string read_file(const std::string& path);

}  // namespace volskin
