// Frame indices in messages, as runs: "frames 3, 7-9, 12".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace volskin {

/// "frames 3, 7-9, 12" / "frame 4" for increasing frame indices; after 8 runs, "...".
std::string frame_list(const std::vector<size_t>& frames);

}  // namespace volskin
