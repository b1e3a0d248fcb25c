#include "bake/memory_bake.h"

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "volskin/errors.h"

namespace volskin {
namespace {

class CallbackSink : public FrameSink {
public:
  CallbackSink(const SinkSpec& spec, const FrameCallback& on_frame)
      : first_(spec.first_frame), frames_(spec.times.size()),
        values_(spec.character ? spec.character->rest_positions.size() : 0), on_frame_(on_frame) {}

  SinkNeeds needs() const override { return {.in_order = true}; }

  void write(const FrameView& f, std::string&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t i = f.index - first_;
    if (f.index < first_ || i < next_ || i >= frames_ || early_.count(i))
      throw InternalError("bake_to_memory: frame " + std::to_string(f.index) + " again or out of range");
    if (i != next_) {
      early_.emplace(i, Early{f.time, std::vector<double>(f.positions, f.positions + values_)});
      return;
    }
    on_frame_(FrameView{f.index, f.time, f.positions, nullptr, nullptr});
    ++next_;
    for (auto it = early_.find(next_); it != early_.end(); it = early_.find(next_)) {
      on_frame_(FrameView{first_ + next_, it->second.time, it->second.positions.data(), nullptr, nullptr});
      early_.erase(it);
      ++next_;
    }
  }

  std::string output() const override { return ""; }

private:
  struct Early {
    double time = 0;
    std::vector<double> positions;
  };
  size_t first_, frames_, values_;
  const FrameCallback& on_frame_;
  std::mutex mutex_;
  size_t next_ = 0;                 // frames 0..next_-1 (of the bake) were handed over
  std::map<size_t, Early> early_;   // frames that came before their turn
};

}  // namespace

void check_in_memory(const BakeOptions& o) {
  if (!o.output_dir.empty()) throw OptionError("output_dir", "an in-memory bake writes no output folder");
  if (!o.report_path.empty() || !o.component_report_path.empty())
    throw OptionError("report_path", "an in-memory bake writes no report file (its report is BakeSummary::rows)");
  if (!o.frames.empty())
    throw OptionError("frames", "an in-memory bake takes a range of frames (first_frame, last_frame), not a list");
  if (!o.make_sink && o.format != OutputFormat::None)
    throw OptionError("format", "an in-memory bake writes no frame files: format None, or a sink of one's own (make_sink)");
}

std::unique_ptr<FrameSink> make_callback_sink(const SinkSpec& spec, const FrameCallback& on_frame) {
  return std::make_unique<CallbackSink>(spec, on_frame);
}

BakeSummary bake_to_memory(const Character& ch, BakeOptions options, const FrameCallback& on_frame,
                           const ProgressFn& progress) {
  options.in_memory = true;
  options.format = OutputFormat::None;
  options.make_sink = nullptr;
  if (on_frame) options.make_sink = [&on_frame](const SinkSpec& spec) { return make_callback_sink(spec, on_frame); };
  return bake(ch, options, progress);
}

}  // namespace volskin
