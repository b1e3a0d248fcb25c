#include "volskin/clip_list.h"

#include <algorithm>
#include <sstream>

#include "volskin/errors.h"
#include "volskin/pose.h"

namespace volskin {

bool names_several_clips(const Character& ch, const std::string& animation) {
  if (animation == "all") return true;
  return animation.find(',') != std::string::npos &&
         std::none_of(ch.clips.begin(), ch.clips.end(), [&](const Clip& c) { return c.name == animation; });
}

std::vector<size_t> listed_clips(const Character& ch, const std::string& animation) {
  std::vector<size_t> out;
  if (animation == "all") {
    for (size_t i = 0; i < ch.clips.size(); ++i) out.push_back(i);
    return out;
  }
  std::string item;
  std::stringstream list(animation);
  while (std::getline(list, item, ',')) {
    if (item.empty()) throw OptionError("animation", "'" + animation + "' has an empty name in its list");
    const Clip* clip = find_clip(ch, item);
    if (!clip) throw OptionError("animation", "'" + animation + "': the file has no animation");
    const size_t i = size_t(clip - ch.clips.data());
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  return out;
}

}  // namespace volskin
