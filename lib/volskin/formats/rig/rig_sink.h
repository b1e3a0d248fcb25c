// The sink of --format rig (the rig); its descriptor is formats/rig/descriptor.cpp.
#pragma once

#include <memory>

#include "volskin/frame_sink.h"

namespace volskin {

/// Writes into spec.output_dir; spec.character must outlive the sink.
std::unique_ptr<FrameSink> make_rig_sink(const SinkSpec& spec);

}  // namespace volskin
