// The sink of `--format vat` (OutputFormat::Vat): vertex animation textures
// for game engines. The README's "Vertex animation textures" section is the
// reference for the files, the layout and what an engine reconstructs.
#pragma once

#include <memory>

#include "formats/vat/vat_layout.h"
#include "volskin/frame_sink.h"

namespace volskin {

/// Writes into spec.output_dir, as the bake goes: positions.exr (and
/// normals.exr unless spec.vat.normals is false), frame k's rows once
/// frames 0..k are done; at finish(), mesh.glb (the rest mesh with its
/// materials and TEXCOORD_1, the lookup UVs) and vat.json.
///
/// quantize() replaces positions by what an engine reconstructs from the
/// texture (float32 rest + the stored texel), so the bake's report measures
/// that; write() takes frames in any order from any thread and keeps the
/// ones that arrive early in a small reorder buffer until the frames before
/// them are written (needs().in_order: the bake then runs at most 2 frames a
/// thread ahead, so the buffer holds at most 2 * threads - 1 frames).
///
/// `spec.character` must carry its document (load_character) and
/// `spec.topology` must be its topology. Throws InputError (no vertices, a
/// texture over OpenEXR's 2^30 rows), OptionError ("vat.max_width" of 0) and
/// OutputError (the folder cannot be written).
std::unique_ptr<FrameSink> make_vat_sink(const SinkSpec& spec);

/// The same sink for positions quantized elsewhere (a farm's tasks:
/// farm_vat.h): vat.json reports `measured`, what their quantize() measured,
/// besides what this sink's own quantize() adds.
std::unique_ptr<FrameSink> make_vat_sink(const SinkSpec& spec, const VatErrorStats& measured);

/// The layout make_vat_sink(spec) uses; throws as make_vat_sink.
VatLayout make_vat_sink_layout(const SinkSpec& spec);

}  // namespace volskin
