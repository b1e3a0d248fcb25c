// Per-frame binary glTF (.glb): the frame as one static mesh (no skin, no
// animation), vertices in Character (glTF) order -- the OBJ output's order --
// with the character's triangles, TEXCOORD_0 and, per primitive, the input's
// material with its textures, samplers and images (embedded, or files beside
// the frames that every frame refers to by a relative uri).
//
// Only positions, normals and the POSITION bounds change from frame to frame,
// so the whole file is laid out once, in the constructor, as a byte template:
// a frame copies it, writes its floats into the BIN chunk and its bounds into
// fixed-width slots of the JSON chunk. Nothing is serialised per frame.
//
// float32: the file stores float32, so a reader gets back float(x) for every
// coordinate x (round to nearest even, C++'s double -> float conversion), not
// x. To report what the file holds -- its volume, its drift -- measure
// round_to_float32(positions), not the doubles that were passed in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "output/obj_materials.h"
#include "volskin/character.h"

namespace volskin {

class GlbBuilder;
class GltfDocument;
struct Appearance;

/// out[i] = double(float(in[i])): what a reader of a float32 file gets back.
/// `in` and `out` may be the same array.
void round_to_float32(const double* in, size_t count, double* out);

class GlbSequenceWriter {
public:
  /// `ch` must carry its input document (load_character), whose path locates
  /// external images. Reads every image that
  /// a used material needs, once. An image that cannot be read is left out,
  /// with the textures that use it, and noted in warnings(); so are texture
  /// references through TEXCOORD_1 and up (only TEXCOORD_0 is written).
  /// A primitive without vertices or triangles is not written (glTF
  /// accessors need count >= 1); its vertices stay in the buffer, unused.
  /// The document is not used after the constructor.
  ///
  /// `texcoord1` (2 floats per vertex, Character order), when given, is
  /// written as every primitive's TEXCOORD_1 (the vertex animation texture
  /// lookup); a primitive without TEXCOORD_0 then gets a zero TEXCOORD_0, as
  /// glTF numbers texture coordinate sets from 0 without gaps. Without it
  /// the file is as before, byte for byte.
  ///
  /// `embed_images` false: the images are not in the .glb but files beside it
  /// (image_files(), named by the images' relative uri), so that a sequence
  /// of frames holds each image once.
  explicit GlbSequenceWriter(const Character& ch, const std::vector<float>* texcoord1 = nullptr,
                             bool embed_images = true);

  /// Formats one frame into `buffer` (reused between frames: no allocation
  /// once it has grown to size()). `positions`, `normals`: 3 doubles per
  /// vertex, Character order, written as float32. A normal more than 1e-4 off
  /// unit length (after rounding) is renormalised, a zero or non-finite one is
  /// written as (0, 0, 1): the validator requires unit normals. Positions must
  /// be finite. Safe to call from several threads at once.
  void format(const double* positions, const double* normals, std::string& buffer) const;

  /// Bytes of every frame file.
  size_t size() const { return template_.size(); }
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Without embedding: the image files every frame refers to (texture_<i>.<ext>).
  const std::vector<ObjFile>& image_files() const { return image_files_; }

private:
  struct Bounds {
    uint32_t first_vertex = 0, vertex_count = 0;
    size_t max_slot[3] = {0, 0, 0}, min_slot[3] = {0, 0, 0};  // in template_: fixed-width number fields
  };
  struct Json;  // the accessors and primitives as glTF JSON (glb_sequence.cpp)
  void choose_primitives(const GltfDocument& input, const Character& ch);
  void lay_out_primitives(const GltfDocument& input, const Character& ch, const std::vector<float>* texcoord1,
                          GlbBuilder& b, Json& out);
  std::string document(const GltfDocument& input, const Character& ch, Json& laid_out, Appearance look,
                       const GlbBuilder& b) const;
  std::string place_slots(const std::string& dumped);

  uint32_t vertex_count_ = 0;
  std::vector<size_t> written_;   // Character::primitives with vertices and triangles
  std::set<int> used_materials_;  // input materials of the written primitives
  size_t positions_in_bin_ = 0, normals_in_bin_ = 0;
  std::string template_;
  size_t positions_at_ = 0, normals_at_ = 0;  // in template_
  std::vector<Bounds> bounds_;               // one per written primitive
  std::vector<std::string> warnings_;
  std::vector<ObjFile> image_files_;
};

}  // namespace volskin
