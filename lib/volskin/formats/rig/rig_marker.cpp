#include "formats/rig/rig_marker.h"

#include <cmath>

#include "gltf/document.h"
#include "gltf/json_view.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

using json = nlohmann::json;

json clip_object(int clip, size_t first_frame, const std::vector<double>& t) {
  json times = json::array();
  for (double x : t) times.push_back(x);
  json m = json::object();
  m["clip"] = clip;
  m["first_frame"] = int(first_frame);
  m["times"] = std::move(times);
  return m;
}

// m[key] when `m` is an object that has it, else null.
const json& marker_member(const json& m, const char* key) {
  static const json none;
  if (!m.is_object()) return none;
  const auto it = m.find(key);
  return it == m.end() ? none : *it;
}

// {clip, first_frame, times[, folder]} of `m` into `c`, checked; `fail` throws.
template <class Fail>
void read_clip(const json& m, size_t animations, RigMarkerClip& c, const Fail& fail) {
  if (!m.is_object() || !marker_member(m, "clip").is_number_integer() ||
      !marker_member(m, "first_frame").is_number_integer() || !marker_member(m, "times").is_array())
    fail("expected {clip, first_frame, times}");
  c.clip = m["clip"].get<int>();
  if (c.clip < -1 || c.clip >= int(animations))
    fail("clip " + std::to_string(c.clip) + " does not exist (" + std::to_string(animations) + " animations)");
  const int first = m["first_frame"].get<int>();
  if (first < 0) fail("first_frame is negative");
  c.first_frame = size_t(first);
  const json& times = m["times"];
  c.times.clear();
  for (size_t i = 0; i < times.size(); ++i) {
    const json& t = times[i];
    if (!t.is_number() || !std::isfinite(t.get<double>()) || (i && !(t.get<double>() > c.times.back())))
      fail("times[" + std::to_string(i) + "] is not a finite time after the one before");
    c.times.push_back(t.get<double>());
  }
  if (c.times.empty()) fail("times is empty");
  if (marker_member(m, "folder").is_string()) c.folder = m["folder"].get<std::string>();
}

}  // namespace

bool write_rig_marker(DocumentEdit& edit, const RigMarker& marker) {
  json extras = asset_extras(edit);
  if (extras.is_null()) extras = json::object();
  if (!extras.is_object()) return false;
  json m = clip_object(marker.clip, marker.first_frame, marker.times);
  if (!marker.clips.empty()) {
    json clips = json::array();
    for (const RigMarkerClip& c : marker.clips) {
      json o = clip_object(c.clip, c.first_frame, c.times);
      o["folder"] = c.folder;
      clips.push_back(std::move(o));
    }
    m["clips"] = std::move(clips);
  }
  extras["volskin"] = std::move(m);
  set_asset_extras(edit, extras);
  return true;
}

bool read_rig_marker(const GltfDocument& doc, RigMarker& marker) {
  const json extras = asset_extras(doc);
  if (!extras.is_object() || !extras.contains("volskin")) return false;
  const json& m = extras["volskin"];
  const std::string field = "asset.extras.volskin";
  auto fail = [&](const std::string& what) { throw InputError(doc.path, field, what); };
  const size_t animations = doc.animation_count();
  RigMarkerClip first;
  read_clip(m, animations, first, fail);
  marker.clip = first.clip;
  marker.first_frame = first.first_frame;
  marker.times = std::move(first.times);
  marker.clips.clear();
  if (!m.is_object() || !m.contains("clips")) return true;
  const json& clips = m["clips"];
  if (!clips.is_array()) fail("clips is not an array");
  marker.clips.resize(clips.size());
  for (size_t i = 0; i < marker.clips.size(); ++i)
    read_clip(clips[i], animations, marker.clips[i],
              [&](const std::string& what) { fail("clips[" + std::to_string(i) + "]: " + what); });
  return true;
}

}  // namespace volskin
