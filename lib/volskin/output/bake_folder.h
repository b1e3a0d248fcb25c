// The bake folder's format, in one place: frame files frame_NNNN.<ext>, the
// report volume.csv, and how a folder is prepared for a bake.
#pragma once

#include <cstddef>
#include <map>
#include <string>

namespace volskin {

/// The per-frame report inside a bake folder.
constexpr const char* kReportFileName = "volume.csv";

/// "frame_0007.obj" for (7, "obj"): at least four digits.
std::string frame_file_name(size_t k, const char* ext);

/// Parses a frame file name of any extension in `extensions` (e.g. ".obj"),
/// setting `k`. False for anything else.
bool parse_frame_file_name(const std::string& name, size_t& k, std::initializer_list<const char*> extensions);

/// Frame files of `dir` by frame index. Throws InputError naming both files
/// when two have the same index, and naming the entry when one is not a
/// regular file (or a link to one).
std::map<size_t, std::string> list_frame_files(const std::string& dir, std::initializer_list<const char*> extensions);

/// Creates `dir` if needed. Throws OutputError when it exists and is not empty
/// unless `force`; with `force`, removes earlier frame files, OBJ materials
/// (materials.mtl, texture_*) and temporaries.
void prepare_output_dir(const std::string& dir, bool force);

}  // namespace volskin
