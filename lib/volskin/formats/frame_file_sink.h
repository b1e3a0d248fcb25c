// The part the farm's per-frame sinks share (farm_rig.cpp, farm_vat.cpp): a
// file frame_NNNN.<extension> per frame in the bake folder, removed again
// after a failure.
#pragma once

#include <filesystem>
#include <string>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "volskin/frame_sink.h"

namespace volskin {

class FrameFileSink : public FrameSink {
public:
  FrameFileSink(const SinkSpec& spec, const char* extension)
      : dir_(spec.output_dir), extension_(extension), first_(spec.first_frame), frames_(spec.times.size()) {}
  void discard_from(size_t first) override {
    std::error_code ec;
    for (size_t k = first; k < frames_; ++k) std::filesystem::remove(path(first_ + k), ec);
  }
  std::string output() const override { return dir_; }

protected:
  /// Writes frame `index`'s file (atomically). Throws OutputError.
  void write_frame_file(size_t index, const std::string& bytes) const { write_file_atomic(path(index), bytes); }
  const std::string& dir() const { return dir_; }

private:
  std::string path(size_t index) const {
    return (std::filesystem::path(dir_) / frame_file_name(index, extension_)).string();
  }
  std::string dir_;
  const char* extension_;
  size_t first_, frames_;
};

}  // namespace volskin
