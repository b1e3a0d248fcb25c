// The texture half of `--format vat`: positions.exr (and normals.exr) written
// frame by frame as the bake finishes them, so memory holds one frame's band
// whatever the clip length. The sink that owns it also writes mesh.glb (rest
// mesh + TEXCOORD_1 from VatLayout::uv) and vat.json (vat_json()).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/vat/exr_stream.h"
#include "formats/vat/vat_layout.h"

namespace volskin {

class VatTextureWriter {
public:
  /// Writes `dir`/positions.exr (and `dir`/normals.exr when `normals`),
  /// opened under temporary names with the first frame: `layout.width` x
  /// `layout.height` RGBA in `precision`. `rest_positions`: 3 * N doubles (see
  /// VatEncoder). Throws OutputError.
  VatTextureWriter(const std::string& dir, const VatLayout& layout, const double* rest_positions,
                   VatEncoding encoding, ExrPrecision precision, bool normals);

  /// Encodes and writes the next frame's band (frames come in order 0..K).
  /// `positions`, `normals`: 3 * N doubles, glTF order (`normals` unused,
  /// may be null, without normals.exr). Throws OutputError (VatEncoder's
  /// refusals, I/O); InternalError past the last frame.
  void write_frame(const double* positions, const double* normals);

  /// After frame K: writes the padding rows (texels 0) and renames the
  /// files into place. Throws OutputError, InternalError when frames are
  /// missing. Without finish(), the destructor removes the temporary files.
  void finish();

  const VatEncoder& encoder() const { return encoder_; }
  uint32_t frames_written() const { return frames_; }

private:
  void open();

  VatLayout layout_;
  VatEncoder encoder_;
  std::unique_ptr<ExrStreamWriter> positions_, normals_;
  std::vector<float> band_;  // one frame's rows, reused
  uint32_t frames_ = 0;
  std::string dir_;
  ExrPrecision precision_;
  bool with_normals_;
};

}  // namespace volskin
