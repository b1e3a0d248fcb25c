// The sink of --format glb (glb frames); its descriptor is formats/glb/descriptor.cpp.
#pragma once

#include <memory>

#include "volskin/frame_sink.h"

namespace volskin {

/// Writes into spec.output_dir; spec.character must outlive the sink.
std::unique_ptr<FrameSink> make_glb_sink(const SinkSpec& spec);

}  // namespace volskin
