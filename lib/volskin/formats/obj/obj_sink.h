// The sink of --format obj (OBJ frames); its descriptor is formats/obj/descriptor.cpp.
#pragma once

#include <memory>

#include "volskin/frame_sink.h"

namespace volskin {

/// Writes into spec.output_dir; spec.character must outlive the sink.
std::unique_ptr<FrameSink> make_obj_sink(const SinkSpec& spec);

}  // namespace volskin
