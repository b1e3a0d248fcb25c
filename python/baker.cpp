#include "baker.h"

#include <utility>

#include "bake/work_limits.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"

namespace volskin_py {

using namespace volskin;

std::shared_ptr<LoadedCharacter> load(const std::string& path) {
  auto loaded = std::make_shared<LoadedCharacter>();
  loaded->ch = load_character(path);
  loaded->topo = build_topology(loaded->ch, {.close_holes = true});  // bake()'s default
  return loaded;
}

Baker::Baker(std::shared_ptr<const LoadedCharacter> ch, const BakeOptions& options)
    : ch_(std::move(ch)), options_(options), baker_(std::make_unique<volskin::Baker>(ch_->ch, options)) {
  find_clip(ch_->ch, options_.animation);  // an unknown clip is an error now, not at the first frame
}

Baker::~Baker() = default;

const Clip* Baker::clip(const std::string& spec) const { return find_clip(ch_->ch, spec); }

std::vector<double> Baker::times(const Clip* clip, double fps) const {
  BakeOptions o = options_;
  o.fps = fps;
  if (!(fps > 0) || !std::isfinite(fps) || fps > 10000)
    throw OptionError("fps", "must be a positive number of frames per second (at most 10000)");
  return sample_times(ch_->ch, clip, o);
}

std::unique_ptr<FrameEvaluator> Baker::make_evaluator(const Clip* clip) const { return baker_->make_evaluator(clip); }

void Baker::evaluate(FrameEvaluator& eval, const Clip* clip, size_t index, double time, bool normals,
                     FrameResult& out) {
  out.index = index;
  out.time = time;
  eval.evaluate(clip, time, out.row);
  out.row.frame = index;
  out.positions = eval.positions();
  if (normals) out.normals = eval.normals();
  out.components = eval.components();
}

void Baker::frame(const Clip* clip, double time, bool normals, FrameResult& out) {
  std::lock_guard<std::mutex> lock(frame_mutex_);
  if (!frame_eval_ || clip != frame_clip_) {
    frame_eval_ = make_evaluator(clip);
    frame_clip_ = clip;
  }
  evaluate(*frame_eval_, clip, 0, time, normals, out);
}

BakeSummary Baker::bake(BakeOptions call, std::atomic<bool>& cancel, const ProgressFn& progress) const {
  call.cancel = &cancel;
  return baker_->run(call, call, progress);
}

}  // namespace volskin_py
