// The bake folder's format, in one place: frame files frame_NNNN.<ext>, the
// report volume.csv, the vertex animation texture's files, and how a folder
// is prepared for a bake.
#pragma once

#include <cstddef>
#include <map>
#include <string>

namespace volskin {

/// The per-frame report inside a bake folder.
constexpr const char* kReportFileName = "volume.csv";

/// The files of a vertex animation texture bake (--format vat).
constexpr const char* kVatPositionsFileName = "positions.exr";
constexpr const char* kVatNormalsFileName = "normals.exr";
constexpr const char* kVatMeshFileName = "mesh.glb";
constexpr const char* kVatDescriptionFileName = "vat.json";

/// "frame_0007.obj" for (7, "obj"): at least four digits.
std::string frame_file_name(size_t k, const char* ext);

/// Parses a frame file name of any extension in `extensions` (e.g. ".obj"),
/// setting `k`. False for anything else.
bool parse_frame_file_name(const std::string& name, size_t& k, std::initializer_list<const char*> extensions);

/// Frame files of `dir` by frame index. Throws InputError naming both files
/// when two have the same index.
std::map<size_t, std::string> list_frame_files(const std::string& dir, std::initializer_list<const char*> extensions);

/// Creates `dir` if needed. Throws OutputError when it exists and is not empty
/// unless `force`; with `force`, removes earlier frame files, vertex animation
/// texture files (so that a folder never mixes two bakes) and temporaries.
void prepare_output_dir(const std::string& dir, bool force);

}  // namespace volskin
