// glTF animations: channels (translation, rotation, scale, weights) with
// their samplers' keys checked: times strictly increasing, value counts.
#include <algorithm>

#include "core/strings.h"
#include "gltf/character_builder.h"

namespace volskin {
namespace {

std::string idx(const char* array, size_t i) { return field_index(array, i); }

}  // namespace

void CharacterBuilder::read_animations() {
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const auto& src = model.animations[a];
    Clip clip;
    clip.name = src.name;
    bool any = false;
    for (size_t c = 0; c < src.channels.size(); ++c) {
      Channel out;
      if (!read_channel(a, c, out)) continue;
      if (!any) clip.start = out.times.front(), clip.end = out.times.back();
      clip.start = std::min(clip.start, out.times.front());
      clip.end = std::max(clip.end, out.times.back());
      any = true;
      clip.channels.push_back(std::move(out));
    }
    ch.clips.push_back(std::move(clip));
  }
}

// The channel's target: its node, path and value width. False for a target
// that is not ours (an extension's, an unsupported path: warned).
bool CharacterBuilder::read_channel_target(const tinygltf::AnimationChannel& chn, const std::string& cf,
                                           Channel& out) {
  if (chn.target_node < 0) return false;  // targets defined by extensions: not ours
  if (size_t(chn.target_node) >= ch.nodes.size())
    fail(cf + ".target.node", "node " + std::to_string(chn.target_node) + " does not exist (" +
                                  std::to_string(ch.nodes.size()) + " nodes)");
  out.node = chn.target_node;
  const Node& node = ch.nodes[size_t(out.node)];
  if (chn.target_path == "translation") out.path = ChannelPath::Translation, out.width = 3;
  else if (chn.target_path == "rotation") out.path = ChannelPath::Rotation, out.width = 4;
  else if (chn.target_path == "scale") out.path = ChannelPath::Scale, out.width = 3;
  else if (chn.target_path == "weights") {
    out.path = ChannelPath::Weights;
    const int mesh = node.mesh;
    const size_t targets = mesh >= 0 ? model.meshes[size_t(mesh)].primitives.empty()
                                           ? 0
                                           : model.meshes[size_t(mesh)].primitives[0].targets.size()
                                     : 0;
    if (targets == 0)
      fail(cf + ".target", "animates weights of node " + std::to_string(out.node) +
                               ", which has no morph targets");
    out.width = int(targets);
  } else {
    ch.warnings.push_back(cf + ".target.path: '" + chn.target_path + "' is not supported; channel ignored");
    return false;
  }
  if (node.has_matrix && out.path != ChannelPath::Weights)
    fail(cf + ".target.node", "node " + std::to_string(out.node) +
                                  " is given by a matrix and cannot be animated (glTF 2.0 §3.5.3)");
  return true;
}

bool CharacterBuilder::read_channel(size_t a, size_t c, Channel& out) {
  const auto& src = model.animations[a];
  const std::string af = idx("animations", a);
  const auto& chn = src.channels[c];
  const std::string cf = af + "." + idx("channels", c);
  if (!read_channel_target(chn, cf, out)) return false;
  if (chn.sampler < 0 || size_t(chn.sampler) >= src.samplers.size())
    fail(cf + ".sampler", "sampler " + std::to_string(chn.sampler) + " does not exist (" +
                              std::to_string(src.samplers.size()) + " samplers)");
  const auto& smp = src.samplers[size_t(chn.sampler)];
  const std::string sf = af + "." + idx("samplers", size_t(chn.sampler));
  read_channel_keys(smp, sf, chn.target_path, out);
  return true;
}

// The sampler's interpolation, key times (strictly increasing) and values (as
// many as the times and the target's width need), into `out`.
void CharacterBuilder::read_channel_keys(const tinygltf::AnimationSampler& smp, const std::string& sf,
                                         const std::string& target_path, Channel& out) {
  if (smp.interpolation.empty() || smp.interpolation == "LINEAR") out.interpolation = Interpolation::Linear;
  else if (smp.interpolation == "STEP") out.interpolation = Interpolation::Step;
  else if (smp.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::CubicSpline;
  else fail(sf + ".interpolation", "'" + smp.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");

  // Counts from the metadata first: implicit zeros (no bufferView) cannot be
  // increasing times, and the output's size follows from the input's.
  const AccessorShape in_shape = accessor_shape(model, smp.input, file, sf + ".input");
  if (in_shape.count - in_shape.held > 1)
    fail(sf + ".input", "accessors[" + std::to_string(smp.input) + "] has no bufferView: " +
                            std::to_string(in_shape.count - in_shape.held) +
                            " of its key times would all be 0 s, which cannot strictly increase");
  const AccessorData in = read_accessor(model, smp.input, file, sf + ".input");
  if (in.components != 1 || in.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(sf + ".input", "must be a SCALAR float accessor");
  for (size_t k = 1; k < in.count; ++k)
    if (!(in.values[k] > in.values[k - 1]))
      fail(sf + ".input", "key times must strictly increase: key " + std::to_string(k) + " (" +
                              std::to_string(in.values[k]) + " s) is not after key " +
                              std::to_string(k - 1) + " (" + std::to_string(in.values[k - 1]) + " s)");
  if (out.interpolation == Interpolation::CubicSpline && in.count < 2)
    fail(sf + ".input", "CUBICSPLINE needs at least 2 keys");
  const size_t per_key = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
  const size_t expected = in.count * per_key * size_t(out.width);
  // Type and count from the metadata, before the output is expanded.
  const AccessorShape val_shape = accessor_shape(model, smp.output, file, sf + ".output");
  const bool type_ok = out.path == ChannelPath::Weights ? val_shape.components == 1
                                                        : val_shape.components == out.width;
  if (!type_ok)
    fail(sf + ".output", std::string("must be ") +
                             (out.path == ChannelPath::Weights ? "SCALAR" : out.width == 4 ? "VEC4" : "VEC3") +
                             " for a " + target_path + " channel");
  if (val_shape.count != expected / size_t(val_shape.components))
    fail(sf + ".output", "has " + std::to_string(val_shape.count) + " elements; " + std::to_string(in.count) +
                             " keys need " + std::to_string(expected / size_t(val_shape.components)));
  const AccessorData val = read_accessor(model, smp.output, file, sf + ".output");
  out.times = in.values;
  out.values = val.values;
}

}  // namespace volskin
