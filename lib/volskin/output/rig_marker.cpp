#include "output/rig_marker.h"

#include <tiny_gltf.h>

#include <cmath>

#include "volskin/errors.h"

namespace volskin {

bool write_rig_marker(tinygltf::Model& model, const RigMarker& marker) {
  tinygltf::Value& extras = model.asset.extras;
  if (extras.Type() == tinygltf::NULL_TYPE) extras = tinygltf::Value(tinygltf::Value::Object{});
  if (!extras.IsObject()) return false;
  tinygltf::Value::Array times;
  for (double t : marker.times) times.push_back(tinygltf::Value(t));
  tinygltf::Value::Object m;
  m["clip"] = tinygltf::Value(marker.clip);
  m["first_frame"] = tinygltf::Value(int(marker.first_frame));
  m["times"] = tinygltf::Value(std::move(times));
  extras.Get<tinygltf::Value::Object>()["volskin"] = tinygltf::Value(std::move(m));
  return true;
}

bool read_rig_marker(const tinygltf::Model& model, const std::string& path, RigMarker& marker) {
  const tinygltf::Value& extras = model.asset.extras;
  if (!extras.IsObject() || !extras.Has("volskin")) return false;
  const tinygltf::Value& m = extras.Get("volskin");
  const std::string field = "asset.extras.volskin";
  auto fail = [&](const std::string& what) { throw InputError(path, field, what); };
  if (!m.IsObject() || !m.Get("clip").IsInt() || !m.Get("first_frame").IsInt() || !m.Get("times").IsArray())
    fail("expected {clip, first_frame, times}");
  marker.clip = m.Get("clip").GetNumberAsInt();
  if (marker.clip < -1 || marker.clip >= int(model.animations.size()))
    fail("clip " + std::to_string(marker.clip) + " does not exist (" + std::to_string(model.animations.size()) +
         " animations)");
  const int first = m.Get("first_frame").GetNumberAsInt();
  if (first < 0) fail("first_frame is negative");
  marker.first_frame = size_t(first);
  const tinygltf::Value& times = m.Get("times");
  marker.times.clear();
  for (size_t i = 0; i < times.ArrayLen(); ++i) {
    const tinygltf::Value& t = times.Get(int(i));
    if (!t.IsNumber() || !std::isfinite(t.GetNumberAsDouble()) || (i && !(t.GetNumberAsDouble() > marker.times.back())))
      fail("times[" + std::to_string(i) + "] is not a finite time after the one before");
    marker.times.push_back(t.GetNumberAsDouble());
  }
  if (marker.times.empty()) fail("times is empty");
  return true;
}

}  // namespace volskin
