// The rigged character as volskin sees it after loading and validation: flat,
// contiguous arrays in glTF order, independent of the glTF parser.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "volskin/math.h"

namespace volskin {

class GltfDocument;  // the parsed file (gltf/document.h); opaque here

struct Node {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  bool has_matrix = false;  // a node given by `matrix` cannot be animated
  Mat4 matrix = identity4();
  Vec3 translation;
  Quat rotation;
  Vec3 scale{1, 1, 1};
  int mesh = -1;
  int skin = -1;
};

struct Skin {
  std::string name;
  std::vector<int> joints;          // node indices
  std::vector<Mat4> inverse_bind;   // one per joint (identity when absent)
  int joint_offset = 0;             // index of joints[0] in the flattened joint list
};

enum class ChannelPath { Translation, Rotation, Scale, Weights };
enum class Interpolation { Linear, Step, CubicSpline };

struct Channel {
  int node = -1;
  ChannelPath path = ChannelPath::Translation;
  Interpolation interpolation = Interpolation::Linear;
  int width = 3;               // components per key value: 3, 4 or the morph target count
  std::vector<double> times;   // strictly increasing
  std::vector<double> values;  // times.size() * width, or * 3 * width for CUBICSPLINE
};

struct Clip {
  std::string name;
  std::vector<Channel> channels;
  double start = 0, end = 0;  // key range over all channels
};

/// One skinned mesh node: its vertices and triangles are a contiguous range of
/// the character's arrays.
struct Instance {
  int node = -1;
  int mesh = -1;
  int skin = -1;
  uint32_t first_vertex = 0, vertex_count = 0;
  uint32_t first_triangle = 0, triangle_count = 0;
  // Morph targets (POSITION deltas), dense: target t, local vertex v at
  // morph_deltas[(t * vertex_count + v) * 3].
  int morph_target_count = 0;
  std::vector<double> morph_deltas;
  std::vector<double> default_weights;  // node.weights, else mesh.weights, else zeros
};

/// Where one glTF primitive ended up, for `info` and messages.
struct PrimitiveRange {
  int instance = -1;
  int mesh = -1, primitive = -1;
  uint32_t first_vertex = 0, vertex_count = 0;
  uint32_t first_triangle = 0, triangle_count = 0;
  bool has_uv = false;
};

struct Character {
  std::string source;  // file path as given, for messages
  // The parsed file it was loaded from (load_character), which the glb and rig
  // writers carry over; null for a character built in code.
  std::shared_ptr<const GltfDocument> document;

  std::vector<Node> nodes;
  std::vector<int> node_order;  // parents before children
  std::vector<Skin> skins;
  int joint_count = 0;          // flattened over all skins
  std::vector<Clip> clips;
  std::vector<std::string> mesh_names;

  std::vector<Instance> instances;
  std::vector<PrimitiveRange> primitives;

  // Per vertex, glTF order (instances in node order, then primitive by primitive).
  std::vector<double> rest_positions;  // 3 per vertex, as stored (float -> double, exact)
  std::vector<double> rest_normals;    // 3 per vertex, zeros where the input had none
  std::vector<float> uvs;              // 2 per vertex (TEXCOORD_0, glTF convention)
  std::vector<uint8_t> has_uv;         // 1 where the vertex's primitive has TEXCOORD_0
  std::vector<uint8_t> has_normal;     // 1 where the vertex's primitive has NORMAL
  std::vector<uint32_t> triangles;     // 3 per triangle, global vertex indices

  // Influences, fixed width per vertex, sorted by joint, padded with weight 0.
  int influences_per_vertex = 0;
  std::vector<uint32_t> influence_joints;  // flattened joint index
  std::vector<double> influence_weights;   // normalised to sum 1

  std::vector<std::string> warnings;
  // Vertices the file holds: the counts of the distinct POSITION accessors of
  // the skinned primitives, so that a mesh instanced by many skinned nodes
  // counts once (BakeOptions::max_instancing); 0 for a character built in code.
  uint32_t file_vertex_count = 0;

  uint32_t vertex_count() const { return uint32_t(rest_positions.size() / 3); }
  uint32_t triangle_count() const { return uint32_t(triangles.size() / 3); }
};

}  // namespace volskin
