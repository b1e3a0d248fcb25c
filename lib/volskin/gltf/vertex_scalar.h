// A per-vertex scalar painted in the input file, read back in Character order:
// a custom attribute (`_VOLSKIN_GAMMA`, SCALAR) or one channel of a vector
// attribute (`COLOR_0.r`). Used for painted correction weights.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"

namespace volskin {

/// One value per Character vertex. `spec` is an attribute name, or a name and
/// a channel `.r`/`.g`/`.b`/`.a` (`.x`/`.y`/`.z`/`.w`). A primitive without the
/// attribute gets `missing` for its vertices and is named in `warnings`. Throws
/// InputError naming the file and field when no primitive has it, when the
/// channel does not exist, or when `ch` has no input document.
std::vector<double> read_vertex_scalar(const Character& ch, const std::string& spec, double missing,
                                       std::vector<std::string>& warnings);

}  // namespace volskin
