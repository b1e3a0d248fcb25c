// A bake never writes over its own input: the files a character was read
// from, and the refusal of an output folder or report that would be one.
#pragma once

#include <string>
#include <vector>

#include "volskin/bake.h"

namespace volskin {

/// The files `ch` was read from: its glTF file and the external buffers and
/// images its uris name (relative to the file's folder, percent-decoded).
std::vector<std::string> input_files(const Character& ch);

/// Throws OptionError("output_dir" or "report") when a file the bake of `opt`
/// would write (a frame, the OBJ materials, the rig, the VAT files, the
/// report, the record) is one of `inputs`, compared as files
/// (std::filesystem::equivalent), not by name.
void check_outputs_not_inputs(const Character& ch, const BakeOptions& opt, const std::vector<std::string>& inputs);

}  // namespace volskin
