// --up and --scale in one place: the sink of any format gets positions and
// normals already in the output's axes and units (OutputAxes), and a copy of
// the character whose rest pose is mapped the same way (the VAT's offsets and
// mesh.glb, the point cache's mesh.obj). The rig is the exception: its
// writer adds a root node instead (its deltas are in bind space).
#pragma once

#include <functional>
#include <memory>

#include "volskin/character.h"
#include "volskin/frame_sink.h"

namespace volskin {

/// Maps `count` points (3 doubles each) in place: Z-up, then the scale.
void to_output_axes(const OutputAxes& axes, double* xyz, size_t count);

/// The inverse of to_output_axes (exact for the axes, within half an ulp of a
/// double for the scale).
void from_output_axes(const OutputAxes& axes, double* xyz, size_t count);

/// A copy of `ch` whose rest positions and normals are in `axes`.
Character character_in_axes(const Character& ch, const OutputAxes& axes);

using SinkMaker = std::function<std::unique_ptr<FrameSink>(const SinkSpec&)>;

/// `make(spec)` (make_frame_sink when `make` is empty), wrapped so that it
/// receives the frames in spec.axes: positions and normals mapped in write(),
/// quantize() applied to the mapped positions (the report then measures the
/// file's positions mapped back, in input units), the sink made on
/// character_in_axes(*spec.character). Which formats get the wrapper is the
/// registry's to say (make_sink_in_axes, formats/registry.h).
std::unique_ptr<FrameSink> make_axes_sink(const SinkSpec& spec, const SinkMaker& make);

}  // namespace volskin
