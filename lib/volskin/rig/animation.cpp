// Animation sampling: clip lookup, frame times and the glTF interpolation rules.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/strings.h"
#include "volskin/errors.h"
#include "volskin/pose.h"

namespace volskin {
namespace {

void slerp(const double* a, const double* b, double s, double* out) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  // Shortest path, as the glTF spec's reference slerp.
  const double sign = d < 0 ? -1.0 : 1.0;
  d = std::abs(d);
  double wa, wb;
  if (d > 1 - 1e-12) {  // nearly equal: the angle is too small for sin() ratios
    wa = 1 - s;
    wb = s;
  } else {
    const double angle = std::acos(std::min(d, 1.0));
    const double sn = std::sin(angle);
    wa = std::sin((1 - s) * angle) / sn;
    wb = std::sin(s * angle) / sn;
  }
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + sign * wb * b[i];
}

void normalize4(double* q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (int i = 0; i < 4; ++i) q[i] /= n;
  else
    q[0] = q[1] = q[2] = 0, q[3] = 1;
}

}  // namespace

void sample_channel(const Channel& c, double time, double* out) {
  const size_t keys = c.times.size();
  const size_t w = size_t(c.width);
  const bool cubic = c.interpolation == Interpolation::CubicSpline;
  // Value of key k: for CUBICSPLINE the middle of (in-tangent, value, out-tangent).
  auto value = [&](size_t k) { return c.values.data() + (cubic ? (3 * k + 1) * w : k * w); };
  auto finish = [&] {
    if (c.path == ChannelPath::Rotation) normalize4(out);
  };
  if (keys == 1 || time <= c.times.front()) {
    std::copy(value(0), value(0) + w, out);
    return finish();
  }
  if (time >= c.times.back()) {
    std::copy(value(keys - 1), value(keys - 1) + w, out);
    return finish();
  }
  const size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), time) - c.times.begin()) - 1;
  const double t0 = c.times[k], t1 = c.times[k + 1], td = t1 - t0;
  const double s = (time - t0) / td;
  switch (c.interpolation) {
    case Interpolation::Step:
      std::copy(value(k), value(k) + w, out);
      break;
    case Interpolation::Linear:
      if (c.path == ChannelPath::Rotation) slerp(value(k), value(k + 1), s, out);
      else
        for (size_t i = 0; i < w; ++i) out[i] = (1 - s) * value(k)[i] + s * value(k + 1)[i];
      break;
    case Interpolation::CubicSpline: {
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
      const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      const double* v0 = value(k);
      const double* b0 = v0 + w;                           // out-tangent of key k
      const double* v1 = value(k + 1);
      const double* a1 = v1 - w;                           // in-tangent of key k+1
      for (size_t i = 0; i < w; ++i)
        out[i] = h00 * v0[i] + td * h10 * b0[i] + h01 * v1[i] + td * h11 * a1[i];
      break;
    }
  }
  finish();
}

const Clip* find_clip(const Character& ch, const std::string& spec) {
  if (spec.empty()) return ch.clips.empty() ? nullptr : &ch.clips.front();
  for (const auto& c : ch.clips)
    if (c.name == spec) return &c;
  for (size_t i = 0; i < ch.clips.size(); ++i)
    if (ch.clips[i].name.empty() && clip_label(ch, i) == spec) return &ch.clips[i];
  const bool numeric = !spec.empty() && std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (numeric && spec.size() < 9) {
    const size_t i = std::stoul(spec);
    if (i < ch.clips.size()) return &ch.clips[i];
  }
  std::string list;
  for (size_t i = 0; i < ch.clips.size(); ++i)
    list += (i ? ", " : "") + std::to_string(i) + " '" + clip_label(ch, i) + "'";
  throw InputError(ch.source, "animations",
                   "no animation named or numbered '" + spec + "' (" +
                       (ch.clips.empty() ? std::string("the file has none") : "available: " + list) + ")");
}

std::string clip_label(const Character& ch, size_t i) {
  if (i >= ch.clips.size())
    throw InputError(ch.source, field_index("animations", i),
                     "does not exist (" + std::to_string(ch.clips.size()) + " animations)");
  return ch.clips[i].name.empty() ? "animation_" + std::to_string(i) : ch.clips[i].name;
}

std::vector<double> frame_times(double start, double end, double fps) {
  const double span = std::max(0.0, end - start);
  if (!(span * fps < 1e9)) throw InternalError("frame_times: too many frames");  // callers check first
  const long frames = std::lround(span * fps);
  std::vector<double> t(size_t(frames) + 1);
  for (long k = 0; k <= frames; ++k) t[size_t(k)] = std::min(start + double(k) / fps, end);
  return t;
}

Pose make_pose(const Character& ch) {
  Pose p;
  const size_t n = ch.nodes.size();
  p.translation.resize(n);
  p.rotation.resize(n);
  p.scale.resize(n);
  p.global.assign(n, identity4());
  p.joint_matrices.assign(size_t(ch.joint_count) * 12, 0.0);
  size_t offset = 0;
  for (const auto& inst : ch.instances) {
    p.morph_offset.push_back(offset);
    offset += size_t(inst.morph_target_count);
  }
  p.morph_weights.assign(offset, 0.0);
  sample_clip(ch, nullptr, 0.0, p);
  return p;
}

void sample_clip(const Character& ch, const Clip* clip, double time, Pose& p) {
  for (size_t i = 0; i < ch.nodes.size(); ++i) {
    p.translation[i] = ch.nodes[i].translation;
    p.rotation[i] = ch.nodes[i].rotation;
    p.scale[i] = ch.nodes[i].scale;
  }
  for (size_t i = 0; i < ch.instances.size(); ++i)
    std::copy(ch.instances[i].default_weights.begin(), ch.instances[i].default_weights.end(),
              p.morph_weights.begin() + long(p.morph_offset[i]));
  if (!clip) return;
  for (const Channel& c : clip->channels) {
    const size_t node = size_t(c.node);
    switch (c.path) {
      case ChannelPath::Translation: sample_channel(c, time, &p.translation[node].x); break;
      case ChannelPath::Scale: sample_channel(c, time, &p.scale[node].x); break;
      case ChannelPath::Rotation: sample_channel(c, time, &p.rotation[node].x); break;
      case ChannelPath::Weights:
        for (size_t i = 0; i < ch.instances.size(); ++i)
          if (ch.instances[i].node == c.node && ch.instances[i].morph_target_count == c.width)
            sample_channel(c, time, p.morph_weights.data() + p.morph_offset[i]);
        break;
    }
  }
}

}  // namespace volskin
