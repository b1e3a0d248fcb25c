#include "formats/rig/rig_marker.h"

#include <tiny_gltf.h>

#include <cmath>

#include "volskin/errors.h"

namespace volskin {
namespace {

tinygltf::Value::Object clip_object(int clip, size_t first_frame, const std::vector<double>& t) {
  tinygltf::Value::Array times;
  for (double x : t) times.push_back(tinygltf::Value(x));
  tinygltf::Value::Object m;
  m["clip"] = tinygltf::Value(clip);
  m["first_frame"] = tinygltf::Value(int(first_frame));
  m["times"] = tinygltf::Value(std::move(times));
  return m;
}

// {clip, first_frame, times[, folder]} of `m` into `c`, checked; `fail` throws.
template <class Fail>
void read_clip(const tinygltf::Value& m, const tinygltf::Model& model, RigMarkerClip& c, const Fail& fail) {
  if (!m.IsObject() || !m.Get("clip").IsInt() || !m.Get("first_frame").IsInt() || !m.Get("times").IsArray())
    fail("expected {clip, first_frame, times}");
  c.clip = m.Get("clip").GetNumberAsInt();
  if (c.clip < -1 || c.clip >= int(model.animations.size()))
    fail("clip " + std::to_string(c.clip) + " does not exist (" + std::to_string(model.animations.size()) +
         " animations)");
  const int first = m.Get("first_frame").GetNumberAsInt();
  if (first < 0) fail("first_frame is negative");
  c.first_frame = size_t(first);
  const tinygltf::Value& times = m.Get("times");
  c.times.clear();
  for (size_t i = 0; i < times.ArrayLen(); ++i) {
    const tinygltf::Value& t = times.Get(int(i));
    if (!t.IsNumber() || !std::isfinite(t.GetNumberAsDouble()) || (i && !(t.GetNumberAsDouble() > c.times.back())))
      fail("times[" + std::to_string(i) + "] is not a finite time after the one before");
    c.times.push_back(t.GetNumberAsDouble());
  }
  if (c.times.empty()) fail("times is empty");
  if (m.Has("folder") && m.Get("folder").IsString()) c.folder = m.Get("folder").Get<std::string>();
}

}  // namespace

bool write_rig_marker(tinygltf::Model& model, const RigMarker& marker) {
  tinygltf::Value& extras = model.asset.extras;
  if (extras.Type() == tinygltf::NULL_TYPE) extras = tinygltf::Value(tinygltf::Value::Object{});
  if (!extras.IsObject()) return false;
  tinygltf::Value::Object m = clip_object(marker.clip, marker.first_frame, marker.times);
  if (!marker.clips.empty()) {
    tinygltf::Value::Array clips;
    for (const RigMarkerClip& c : marker.clips) {
      tinygltf::Value::Object o = clip_object(c.clip, c.first_frame, c.times);
      o["folder"] = tinygltf::Value(c.folder);
      clips.push_back(tinygltf::Value(std::move(o)));
    }
    m["clips"] = tinygltf::Value(std::move(clips));
  }
  extras.Get<tinygltf::Value::Object>()["volskin"] = tinygltf::Value(std::move(m));
  return true;
}

bool read_rig_marker(const tinygltf::Model& model, const std::string& path, RigMarker& marker) {
  const tinygltf::Value& extras = model.asset.extras;
  if (!extras.IsObject() || !extras.Has("volskin")) return false;
  const tinygltf::Value& m = extras.Get("volskin");
  const std::string field = "asset.extras.volskin";
  auto fail = [&](const std::string& what) { throw InputError(path, field, what); };
  RigMarkerClip first;
  read_clip(m, model, first, fail);
  marker.clip = first.clip;
  marker.first_frame = first.first_frame;
  marker.times = std::move(first.times);
  marker.clips.clear();
  if (!m.Has("clips")) return true;
  const tinygltf::Value& clips = m.Get("clips");
  if (!clips.IsArray()) fail("clips is not an array");
  marker.clips.resize(clips.ArrayLen());
  for (size_t i = 0; i < marker.clips.size(); ++i)
    read_clip(clips.Get(int(i)), model, marker.clips[i],
              [&](const std::string& what) { fail("clips[" + std::to_string(i) + "]: " + what); });
  return true;
}

}  // namespace volskin
