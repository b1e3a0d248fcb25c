#include <algorithm>
#include <cmath>

#include "core/strings.h"
#include "gltf/accessor.h"
#include "formats/rig/rig_edit.h"
#include "volskin/pose.h"

namespace volskin {
namespace {

std::string field(const char* array, size_t i) { return field_index(array, i); }

Interpolation interpolation_of(const std::string& s) {
  if (s == "STEP") return Interpolation::Step;
  if (s == "CUBICSPLINE") return Interpolation::CubicSpline;
  return Interpolation::Linear;
}

// Weights of the new targets at time t: hat functions on the key times, 1 at
// their own key, 0 at the neighbours'. Before the first key and after the
// last they stay at 1 (clamped) unless a fade time is given (a frame
// selection inside the clip): then they fall linearly to 0 by that time.
void hat_weights(const WeightKeys& keys, double t, float* w) {
  const std::vector<float>& k = keys.times;
  const size_t n = k.size();
  std::fill(w, w + n, 0.0f);
  auto fade = [](double t, float from, float to) {  // 0 at `from`, 1 at `to`
    if (std::isnan(from)) return 1.0f;
    return float(std::clamp((t - double(from)) / (double(to) - double(from)), 0.0, 1.0));
  };
  if (t <= k.front()) {
    w[0] = fade(t, keys.fade_in, k.front());
    return;
  }
  if (t >= k.back()) {
    w[n - 1] = fade(t, keys.fade_out, k.back());
    return;
  }
  const size_t i = size_t(std::upper_bound(k.begin(), k.end(), float(t)) - k.begin()) - 1;
  const double a = (t - double(k[i])) / (double(k[i + 1]) - double(k[i]));
  w[i] = float(1 - a);
  w[i + 1] = float(a);
}

// The node's existing weights channel in animation `anim` (index `c` in its
// channels), read back as a Channel; `keys` gets its key times, plus, for
// STEP, a key one float32 ulp before each (the step becomes a ramp that short).
Channel read_old_channel(const GltfDocument& input, int anim, int c, size_t old_count, std::vector<double>& keys) {
  const int s = input.channel(anim, size_t(c)).sampler;
  const SamplerFacts smp = input.sampler(anim, s);
  const std::string sf = field("animations", size_t(anim)) + "." + field("samplers", size_t(s));
  Channel old;
  old.path = ChannelPath::Weights;
  old.interpolation = interpolation_of(smp.interpolation);
  old.width = int(old_count);
  old.times = read_accessor(input, smp.input, sf + ".input").values;
  old.values = read_accessor(input, smp.output, sf + ".output").values;
  keys = old.times;
  if (old.interpolation == Interpolation::Step)
    for (size_t j = 1; j < old.times.size(); ++j) {
      const float before = std::nextafter(float(old.times[j]), -INFINITY);
      if (double(before) > old.times[j - 1]) keys.push_back(before);
    }
  return old;
}

// Points the node's channel (index c, or a new one when c < 0) at `smp`,
// replacing its sampler when no other channel shares it.
void set_weights_sampler(DocumentEdit& m, int anim, int c, int node, const SamplerFacts& smp) {
  if (c >= 0) {
    const int s = m.channel(anim, size_t(c)).sampler;
    if (m.sampler_users(anim, s) == 1)
      m.replace_sampler(anim, s, smp);
    else
      m.set_channel_sampler(anim, size_t(c), m.add_sampler(anim, smp));
    return;
  }
  m.add_channel(anim, m.add_sampler(anim, smp), node, "weights");
}

// The weights channel of one skinned node in a corrected clip: its own
// targets as before (sampled at the union of the keys), the new ones the sum
// of the hat functions of the clip's frames they store (0 for the targets of
// other clips). `plain_times` is the key accessor shared by nodes that merge nothing.
void add_baked_channel(const Instance& inst, const InstanceTargets& targets, const RigClipKeys& clip, int& plain_times,
                       RigEdit& e) {
  const int anim = clip.anim;
  const WeightKeys& weight_keys = clip.keys;
  const size_t frames = weight_keys.times.size();
  const size_t old_count = size_t(inst.morph_target_count), width = old_count + targets.count();
  int c = -1;
  for (size_t j = 0; j < e.m.channel_count(anim) && c < 0; ++j)
    if (const ChannelFacts ch = e.m.channel(anim, j); ch.node == inst.node && ch.path == "weights") c = int(j);

  std::vector<double> keys;
  Channel old;
  if (c >= 0) old = read_old_channel(e.m.input(), anim, c, old_count, keys);
  for (float t : weight_keys.times) keys.push_back(t);
  for (float t : {weight_keys.fade_in, weight_keys.fade_out})
    if (!std::isnan(t)) keys.push_back(t);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  std::vector<float> out(keys.size() * width, 0.0f), hats(frames);
  std::vector<double> old_w(old_count);
  for (size_t j = 0; j < keys.size(); ++j) {
    float* row = out.data() + j * width;
    if (c >= 0) sample_channel(old, keys[j], old_w.data());
    else old_w = inst.default_weights;
    for (size_t t = 0; t < old_count; ++t) row[t] = float(old_w[t]);
    hat_weights(weight_keys, keys[j], hats.data());
    for (size_t k = 0; k < frames; ++k)
      if (const int target = targets.of_frame[clip.first + k]; target >= 0 && hats[k] != 0)
        row[old_count + size_t(target)] += hats[k];
  }
  int input_accessor;
  if (c < 0 && plain_times >= 0) {
    input_accessor = plain_times;
  } else {
    std::vector<float> kf(keys.begin(), keys.end());
    input_accessor = e.floats(e.animation, kf.data(), kf.size(), 1, true);
    if (c < 0) plain_times = input_accessor;
  }
  SamplerFacts smp;
  smp.input = input_accessor;
  smp.output = e.floats(e.animation, out.data(), out.size(), 1, false);
  smp.interpolation = "LINEAR";
  set_weights_sampler(e.m, anim, c, inst.node, smp);
}

// Weights channels of the skinned nodes in the other animations: zeros for
// the new targets (those animations play uncorrected).
void widen_other_animations(const Character& ch, const std::vector<RigClipKeys>& clips,
                            const std::vector<InstanceTargets>& targets, RigEdit& e) {
  const GltfDocument& input = e.m.input();
  for (size_t ai = 0; ai < input.animation_count(); ++ai) {
    if (std::any_of(clips.begin(), clips.end(), [&](const RigClipKeys& c) { return c.anim == int(ai); })) continue;
    const int a = int(ai);
    for (size_t j = 0; j < e.m.channel_count(a); ++j) {
      const ChannelFacts channel = e.m.channel(a, j);
      if (channel.path != "weights" || channel.node < 0 || size_t(channel.node) >= e.node_instance.size() ||
          e.node_instance[size_t(channel.node)] < 0)
        continue;
      const size_t i = size_t(e.node_instance[size_t(channel.node)]);
      const Instance& inst = ch.instances[i];
      if (targets[i].count() == 0) continue;
      const size_t old_count = size_t(inst.morph_target_count), width = old_count + targets[i].count();
      const int s = channel.sampler;
      const std::string sf = field("animations", ai) + "." + field("samplers", size_t(s));
      const std::vector<double> v = read_accessor(input, input.sampler(a, s).output, sf + ".output").values;
      const size_t blocks = v.size() / old_count;  // keys, or 3 per key for CUBICSPLINE
      std::vector<float> out(blocks * width, 0.0f);
      for (size_t k = 0; k < blocks; ++k)
        for (size_t t = 0; t < old_count; ++t) out[k * width + t] = float(v[k * old_count + t]);
      const int output_accessor = e.floats(e.animation, out.data(), out.size(), 1, false);
      if (e.m.sampler_users(a, s) == 1)
        e.m.set_sampler_output(a, s, output_accessor);
      else
        e.m.set_channel_sampler(a, j, e.m.copy_sampler(a, s, output_accessor));
    }
  }
}

}  // namespace

void add_weights_channels(const Character& ch, std::vector<RigClipKeys> clips,
                          const std::vector<InstanceTargets>& targets, bool widen_others, RigEdit& e) {
  const bool any = std::any_of(targets.begin(), targets.end(), [](const InstanceTargets& t) { return t.count() > 0; });
  if (!any) return;  // nothing to correct: the input's animations as they were
  if (clips.size() == 1 && clips[0].anim < 0 && clips[0].keys.times.size() > 1) {
    clips[0].anim = e.m.add_animation("volskin");
  }
  if (clips.size() == 1 && clips[0].anim < 0) {
    // No animation: the single frame's correction is the default pose.
    for (size_t i = 0; i < ch.instances.size(); ++i) {
      if (targets[i].count() == 0) continue;
      std::vector<double> weights = ch.instances[i].default_weights;
      weights.push_back(1.0);
      e.m.set_node_weights(ch.instances[i].node, weights);
    }
  } else {
    for (const RigClipKeys& clip : clips) {
      int plain_times = -1;
      for (size_t i = 0; i < ch.instances.size(); ++i)
        if (targets[i].count() > 0) add_baked_channel(ch.instances[i], targets[i], clip, plain_times, e);
    }
  }
  if (widen_others) widen_other_animations(ch, clips, targets, e);
}

}  // namespace volskin
