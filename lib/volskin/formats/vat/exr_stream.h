// A streaming scanline OpenEXR writer: RGBA, HALF or FLOAT, ZIP compression
// (lossless), INCREASING_Y, one level (no mipmaps), no tiles. Rows go out in
// increasing order as they are given, so a texture of any height is written
// holding only the rows of one call (plus OpenEXR's 16-line ZIP block).
//
// The file appears whole or not at all: it is written under a temporary name
// in the target's folder (".<name>.tmp<pid>", the pattern prepare_output_dir
// cleans up) and renamed by finish(). OpenEXR is private to the .cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "volskin/frame_sink.h"  // ExrPrecision

namespace volskin {

const char* to_string(ExrPrecision p);  // "half" / "float"

class ExrStreamWriter {
public:
  /// Creates the temporary file and writes the header of a `width` x
  /// `height` RGBA image. Throws OutputError naming `path` when the folder
  /// cannot be written or width/height are not in 1..2^30 (OpenEXR's int
  /// coordinates) or width * height * 16 bytes overflows.
  ExrStreamWriter(const std::string& path, int width, int height, ExrPrecision precision);
  /// Without finish(): closes and removes the temporary file (never throws).
  ~ExrStreamWriter();
  ExrStreamWriter(const ExrStreamWriter&) = delete;
  ExrStreamWriter& operator=(const ExrStreamWriter&) = delete;

  /// Appends `rows` scanlines. `rgba`: rows * width * 4 floats, row-major,
  /// R G B A interleaved, its first row being scanline rows_written(). For
  /// Half each value is rounded to the nearest half (ties to even) -- exact
  /// when the value already is a half. Throws OutputError (nothing written)
  /// when a value is not finite or, for Half, rounds to infinity (|v| >=
  /// 65520), naming the path, row, column and channel; OutputError on I/O
  /// failure; InternalError past `height` rows or after finish().
  void write_rows(const float* rgba, int rows);

  /// Checks all `height` rows were written, completes the file and renames
  /// it to `path`. Throws OutputError (and removes the temporary file) on I/O
  /// failure or when rows are missing; InternalError when called twice.
  void finish();

  int width() const;
  int height() const;
  int rows_written() const;
  const std::string& path() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
