// The in-memory bake (BakeOptions::in_memory, bake_to_memory in volskin/bake.h).
#pragma once

#include <memory>

#include "volskin/bake.h"

namespace volskin {

/// BakeOptions::in_memory: no output_dir, report_path, component_report_path
/// or frame list (they name files); the sink is make_sink's or none (format
/// None). Throws OptionError.
void check_in_memory(const BakeOptions& options);

/// A sink that hands each frame to `on_frame` in frame order, one call at a
/// time: frames that come early are copied and wait (needs().in_order keeps
/// them few). `on_frame` must outlive the sink.
std::unique_ptr<FrameSink> make_callback_sink(const SinkSpec& spec, const FrameCallback& on_frame);

}  // namespace volskin
