// One rig for several clips: each clip's bake gets a sink that adds the clip
// to a shared RigWriter and its frames' bind-space deltas to it; finish()
// writes the one .glb.
#include "volskin/clips_rig.h"

#include <filesystem>

#include "core/file_util.h"
#include "formats/rig/rig_writer.h"
#include "volskin/errors.h"
#include "volskin/frame_sink.h"

namespace fs = std::filesystem;

namespace volskin {

struct ClipsRig::Impl {
  const Character& ch;
  MorphStorage storage;
  bool baked_only, force;
  std::string path;
  RigWriter writer;
  std::vector<int> clips;
};

namespace {

class ClipSink : public FrameSink {
public:
  ClipSink(const SinkSpec& spec, RigWriter& writer, const std::string& folder, bool baked_only,
           const std::string& path)
      : writer_(writer), source_(spec.character->source), vertices_(spec.character->vertex_count()),
        first_(spec.first_frame), path_(path),
        clip_(writer.add_clip({spec.clip, spec.times, {spec.first_frame, spec.time_before, spec.time_after, baked_only, spec.axes},
                               folder})) {}
  SinkNeeds needs() const override { return {.bind_deltas = true}; }
  void write(const FrameView& f, std::string&) override {
    check_rig_deltas(source_, f.index, f.bind_deltas, vertices_);
    writer_.set_frame(clip_, f.index - first_, f.bind_deltas);
  }
  uint64_t estimated_bytes(size_t frames) const override { return uint64_t(frames) * vertices_ * 12; }
  std::string output() const override { return path_ + " (with the other clips, once all are baked)"; }

private:
  RigWriter& writer_;
  std::string source_;
  uint32_t vertices_;
  size_t first_;
  std::string path_;
  size_t clip_;
};

}  // namespace

ClipsRig::ClipsRig(const Character& ch, const BakeOptions& o)
    : impl_(new Impl{ch, o.rig_storage, o.rig_baked_clip_only, o.force,
                     (fs::path(o.output_dir) / (fs::path(ch.source).stem().string() + ".glb")).string(),
                     RigWriter(ch), {}}) {
  std::error_code ec;
  if (!o.force && fs::exists(fs::symlink_status(impl_->path, ec)))
    throw OutputError(impl_->path + " exists: the rig of the clips would replace it (--force to replace it)");
}

ClipsRig::~ClipsRig() = default;

BakeOptions ClipsRig::options_for(BakeOptions o, const std::string& clip, const std::string& folder) {
  o.animation = clip;
  o.output_dir = (fs::path(o.output_dir) / folder).string();
  Impl* impl = impl_.get();
  o.make_sink = [impl, folder](const SinkSpec& spec) -> std::unique_ptr<FrameSink> {
    impl->clips.push_back(spec.clip);
    return std::make_unique<ClipSink>(spec, impl->writer, folder, impl->baked_only, impl->path);
  };
  return o;
}

std::string ClipsRig::finish() {
  write_file_atomic(impl_->path, impl_->writer.finish(impl_->storage));
  return impl_->path;
}

std::vector<std::string> ClipsRig::warnings() const {
  std::vector<std::string> w = impl_->writer.warnings();
  const std::string note = rig_clips_note(impl_->ch, impl_->clips, impl_->baked_only);
  if (!note.empty()) w.push_back(note);
  return w;
}

const std::string& ClipsRig::path() const { return impl_->path; }

}  // namespace volskin
