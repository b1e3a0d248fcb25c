// The rig output's edit of the input model, step by step (rig_writer.cpp calls
// them in order): merge the buffers and embed the images, give each skinned
// node its own mesh, append the morph targets, then the weights channels
// (rig_weights.cpp). New bytes are laid out with the shared GlbBuilder; the
// document is edited and serialised through the glTF seam (gltf/document_edit.h).
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "formats/rig/rig_targets.h"
#include "gltf/document_edit.h"
#include "output/glb_builder.h"
#include "volskin/character.h"

namespace volskin {

/// Bytes for one new bufferView. Accessors are created before the views
/// exist, so each remembers where its view index goes.
struct RigPool {
  std::vector<unsigned char> bytes;
  int target = 0, stride = 0;
  std::vector<std::pair<int, DocumentEdit::ViewRole>> users;  // accessor index, which of its bufferView fields

  size_t append(const void* p, size_t n);
};

struct RigEdit {
  DocumentEdit m;  // the input document with the rig's additions
  GlbBuilder bin;
  RigPool sparse_indices, sparse_values, dense, animation, weights;
  std::vector<int> mesh_of;        // per Character instance: its mesh in m
  std::vector<int> node_instance;  // per node: Character instance, or -1

  explicit RigEdit(const GltfDocument& input);

  /// A new bufferView in m over the bytes of `view`; returns its index.
  int push_view(const GlbBuilder::View& view);
  /// Tightly packed float SCALAR (width 1), VEC3 (3) or VEC4 (4) data in `pool`.
  int floats(RigPool& pool, const float* v, size_t count, int width, bool with_bounds);
  /// A VEC3 float accessor of `count` elements, zero but for the listed ones
  /// (`local` increasing, 3 values each), as a sparse accessor.
  int sparse_vec3(uint32_t count, const std::vector<uint32_t>& local, const std::vector<float>& values);
  /// Appends the pools as bufferViews and points their users at them.
  void lay_out_pools();
};

struct EmbeddedImage {
  bool ok = false;
  std::string bytes, mime_type;
  std::string uri;  // as the input gave it, kept where the bytes cannot be read
};

/// The input's buffers back to back in the BIN chunk, its views rebased, then
/// every image not in a bufferView embedded (or left with its uri).
void merge_buffers_and_images(const GltfDocument& input, const std::vector<EmbeddedImage>& images, RigEdit& e);
/// Each skinned node gets a mesh of its own unless it is the mesh's only user.
void assign_meshes(const Character& ch, RigEdit& e);
/// WEIGHTS_n of the skinned primitives written again, normalised, where the
/// glTF-Validator would find a vertex's not normalised (rig_skin_weights.cpp).
void normalise_skin_weights(const Character& ch, RigEdit& e);
/// The key times of the new targets' weights: target k is 1 at times[k]
/// (float32 frame times). fade_in / fade_out (NaN: none) are the grid times
/// just outside a frame selection: there the new weights are 0, so that the
/// clip plays uncorrected outside the frames baked (a one-frame fade).
struct WeightKeys {
  std::vector<float> times;
  float fade_in = NAN, fade_out = NAN;
};

/// One corrected clip: its animation in the input (-1: the file has none),
/// the key times of its frames, and where its frame 0 is among the rig's
/// frames (InstanceTargets::of_frame).
struct RigClipKeys {
  int anim = -1;
  WeightKeys keys;
  size_t first = 0;
};

/// Each corrected clip's weights channels (merged with an existing one) for
/// the nodes with targets and, with `widen_others`, the other animations'
/// weights channels widened with zeros. Nothing at all when no node has a
/// target. A single clip without animation and with several frames gets a
/// new animation "volskin".
void add_weights_channels(const Character& ch, std::vector<RigClipKeys> clips,
                          const std::vector<InstanceTargets>& targets, bool widen_others, RigEdit& e);

}  // namespace volskin
