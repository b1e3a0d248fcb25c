// Helpers shared by the glTF output tests (glb frames, rig, validator).
#pragma once

#include <tiny_gltf.h>

#include <memory>
#include <string>
#include <vector>

#include "gltf/document.h"
#include "formats/rig/rig_writer.h"
#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace gltf_test {

using namespace volskin;

/// A character with its parsed document; tests may edit `model` and reload().
struct Input {
  explicit Input(const std::string& path);
  std::string path;
  std::shared_ptr<GltfDocument> doc;
  tinygltf::Model& model;  // doc->model
  Character ch;
};
std::unique_ptr<Input> load(const std::string& path);
/// Rebuilds the Character after the test edited the model in memory.
void reload(Input& in);

/// The rest pose's bounding-box diagonal.
double size_of(const Character& ch);
/// Plain LBS of clip `clip` (-1: none) at `t`.
std::vector<double> skin_at(const Character& ch, int clip, double t, Pose& pose);
std::vector<double> skin_at(const Character& ch, int clip, double t);

enum class Pick {
  NearJoints,  // vertices with more than one influence, as the joint weighting moves
  EveryThird,  // a third of the vertices, varying with the frame
};
/// A made-up correction: a known world-space displacement of some vertices in
/// frame k, a few per mille of the character's size. Frame 1 moves nothing.
std::vector<double> displacement(const Character& ch, size_t k, Pick pick);
double max_diff(const std::vector<double>& a, const std::vector<double>& b);

/// A rig built the way the bake will: skin frame k, displace, map back to bind
/// space, set_frame(k).
struct Rig {
  int clip = -1;
  std::vector<double> times;
  std::vector<std::vector<double>> skinned, moved, deltas;  // per frame
  std::unique_ptr<RigWriter> writer;
};
std::unique_ptr<Rig> make_rig(const Input& in, int clip, double fps, Pick pick);
std::string write_scratch(const std::string& dir, const std::string& name, const std::string& bytes);
/// Replays the rig with volskin's loader at every t_k: skinning bind + target k
/// must give the displaced frame.
void check_replay(const Input& in, const Rig& rig, const std::string& glb_path);
/// Between t_k and t_k+1 the viewer blends the two targets linearly.
void check_midpoints(const Input& in, const Rig& rig, const std::string& glb_path);

tinygltf::Model parse_glb(const std::string& bytes);
std::string image_bytes(const tinygltf::Model& m, int image);

/// A frame for the sequence writer: the clip at `t`, displaced like frame k of
/// a correction, with its normals.
struct Frame {
  std::vector<double> positions, normals;
};
Frame make_frame(const Input& in, const Topology& topo, int clip, double t, size_t k);
/// Reads a frame back with tinygltf and checks it against what was written.
void check_frame(const Input& in, const Frame& f, const std::string& bytes);

/// CesiumMan with its texture as a data: URI, which tinygltf drops on loading.
std::string cesium_with_data_uri_image(const std::string& dir);
/// Writes every kind of .glb the tests check into `dir`; returns the paths.
std::vector<std::string> write_all(const std::string& dir);
std::string validator_dir();

}  // namespace gltf_test
