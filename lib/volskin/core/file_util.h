// Output files appear whole or not at all: written to a temporary name in the
// same folder, then renamed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace volskin {

/// Writes `data` to `path` through a temporary file in the same folder and a
/// rename. Throws OutputError naming the path (unwritable folder, full disk).
void write_file_atomic(const std::string& path, const std::string& data);

/// The largest file volskin reads (an input .gltf/.glb, an external buffer or
/// image, a report): 2 GiB. Beyond it the parsers' own sizes (the glTF parser's are
/// 32-bit) and memory would run out first.
constexpr uint64_t kMaxInputFileBytes = uint64_t(1) << 31;

/// Reads a whole regular file of at most kMaxInputFileBytes. A directory, FIFO,
/// device or socket is refused before anything is read (a FIFO with no writer
/// would block, /dev/zero never ends). Throws InputError naming the path.
std::string read_file(const std::string& path);

/// The same checks, then at most the first `max_bytes` bytes (e.g. a GLB
/// header, to refuse a file that is not what it says before reading it all).
std::string read_file_head(const std::string& path, size_t max_bytes);

/// The same checks without reading: "" when `path` names a regular file of at
/// most kMaxInputFileBytes (its size in `size`), else the problem ("does not
/// exist", "is a directory, not a file", ...).
std::string input_file_problem(const std::string& path, uint64_t& size);

/// Is `p` strictly below `root`, both resolved through the links that exist
/// (weakly_canonical)? False when either cannot be resolved.
bool strictly_under(const std::filesystem::path& root, const std::filesystem::path& p);

}  // namespace volskin
