// Several clips in one --animation: "all", or a comma-separated list of names
// or indices ("Walk,Run", "0,2"), as bake, plan and the rig of several clips
// read it.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"

namespace volskin {

/// True when `animation` names several clips: "all", or a list with a comma
/// that is not itself the name of a clip.
bool names_several_clips(const Character& ch, const std::string& animation);

/// The indices of the clips `animation` names (names_several_clips), in its
/// order, each once. Throws OptionError("animation") for an empty name in the
/// list, InputError (find_clip's, listing the clips) for one that matches none.
std::vector<size_t> listed_clips(const Character& ch, const std::string& animation);

}  // namespace volskin
