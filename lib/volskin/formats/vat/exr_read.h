// Reading an OpenEXR image back: the header facts a VAT consumer cares about
// (size, channel types, compression, tiling, line order) and the RGBA pixels
// as floats. Used by the tests and by `volskin diff`. OpenEXR is private to
// the .cpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/vat/exr_stream.h"

namespace volskin {

struct ExrInfo {
  int width = 0, height = 0;            // of the data window
  std::vector<std::string> channels;    // names, as the file lists them (sorted)
  bool uniform_type = true;             // every channel has the same type
  bool half = false;                    // that type is HALF (else FLOAT or UINT)
  bool float32 = false;                 // that type is FLOAT
  std::string compression;              // "none", "zip", "zips", "piz", ... (OpenEXR's names, lower case)
  bool tiled = false;                   // has a tile description (then mipmapped may be true)
  bool mipmapped = false;               // tiled with more than one level
  bool increasing_y = false;            // line order INCREASING_Y
};

struct ExrImage {
  ExrInfo info;
  /// width * height * 4 floats, row 0 = the first scanline in the file
  /// (the top of the image), R G B A interleaved. A missing R, G or B reads
  /// as 0 and a missing A as 1 (OpenEXR's fill). HALF values convert exactly.
  std::vector<float> rgba;
};

/// An open OpenEXR file whose rows are read a range at a time, so that a
/// tall texture (one VAT frame's band after another) is never held whole.
class ExrRowReader {
public:
  /// Opens `path` and reads its header. Throws InputError(path, "", problem)
  /// when it cannot be opened or is not a readable OpenEXR file.
  explicit ExrRowReader(const std::string& path);
  ~ExrRowReader();
  ExrRowReader(const ExrRowReader&) = delete;
  ExrRowReader& operator=(const ExrRowReader&) = delete;

  const ExrInfo& info() const;
  /// Rows first .. first + count - 1 (row 0 = the first scanline) into
  /// `rgba`: count * width * 4 floats, as ExrImage::rgba. Throws InputError
  /// for a damaged pixel block; InternalError outside the image.
  void read_rows(int first, int count, float* rgba);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The header only. Throws InputError(path, "", problem) when the file cannot
/// be opened or is not a readable OpenEXR file.
ExrInfo read_exr_info(const std::string& path);

/// The header and all pixels (4 floats per pixel: mind the size of big
/// textures). Throws InputError as read_exr_info, also for a damaged pixel
/// block.
ExrImage read_exr_rgba(const std::string& path);

}  // namespace volskin
