#include "formats/vat/vat_writer.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "output/bake_folder.h"
#include "volskin/errors.h"

namespace volskin {

namespace fs = std::filesystem;

VatTextureWriter::VatTextureWriter(const std::string& dir, const VatLayout& layout, const double* rest_positions,
                                   VatEncoding encoding, ExrPrecision precision, bool normals)
    : layout_(layout),
      encoder_(layout, rest_positions, encoding, precision),
      band_(layout.band_texels() * 4),
      dir_(dir),
      precision_(precision),
      with_normals_(normals) {}

// With the first frame: the bake holds the folder by then (the sink is made
// before the folder is prepared, and must not write into it).
void VatTextureWriter::open() {
  positions_ = std::make_unique<ExrStreamWriter>((fs::path(dir_) / kVatPositionsFileName).string(), int(layout_.width),
                                                 int(layout_.height), precision_);
  if (with_normals_)
    normals_ = std::make_unique<ExrStreamWriter>((fs::path(dir_) / kVatNormalsFileName).string(), int(layout_.width),
                                                 int(layout_.height), precision_);
}

void VatTextureWriter::write_frame(const double* positions, const double* normals) {
  if (frames_ >= layout_.frames)
    throw InternalError("VatTextureWriter::write_frame: all " + std::to_string(layout_.frames) +
                           " frames are written");
  if (!positions_) open();
  const int rows = int(layout_.rows_per_frame);
  encoder_.encode_positions(frames_, positions, band_.data());
  positions_->write_rows(band_.data(), rows);
  if (normals_) {
    if (!normals) throw InternalError("VatTextureWriter::write_frame: normals.exr needs normals");
    encoder_.encode_normals(frames_, normals, band_.data());
    normals_->write_rows(band_.data(), rows);
  }
  ++frames_;
}

void VatTextureWriter::finish() {
  if (frames_ != layout_.frames)
    throw InternalError("VatTextureWriter::finish: " + std::to_string(frames_) + " of " +
                           std::to_string(layout_.frames) + " frames written");
  std::fill(band_.begin(), band_.end(), 0.0f);
  for (ExrStreamWriter* w : {positions_.get(), normals_.get()}) {
    if (!w) continue;
    for (int left = w->height() - w->rows_written(); left > 0;) {
      const int rows = std::min(left, int(layout_.rows_per_frame));
      w->write_rows(band_.data(), rows);
      left -= rows;
    }
  }
  positions_->finish();
  if (normals_) normals_->finish();
}

}  // namespace volskin
