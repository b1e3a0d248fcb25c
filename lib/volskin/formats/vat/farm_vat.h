// VAT output on a farm (farm_vat.cpp): the tasks' quantized frames, and the
// textures, mesh.glb and vat.json written from them at the merge.
#pragma once

#include <memory>
#include <string>

#include "volskin/bake.h"

namespace volskin {

/// The extension of a task's per-frame VAT data (frame_NNNN.vatframe: the
/// positions as the textures reconstruct them, then the normals when
/// vat.normals, 3 doubles per Character vertex each, as in memory).
constexpr const char* kVatFrameExtension = "vatframe";

/// The file of a chunk (and, until the merge is finished, of its bake folder)
/// holding the VatErrorStats of its frames' quantization (3 doubles).
constexpr const char* kVatErrorsFileName = "vat_errors.bin";

/// The sink of a vat task (BakeOptions::make_sink): quantizes positions as
/// the VAT sink does (the same report rows), writes each frame as
/// frame_NNNN.vatframe and, at finish(), the errors file. Throws InputError
/// for a character with no vertices.
std::unique_ptr<FrameSink> make_vat_frame_sink(const SinkSpec& spec);

/// Joins the errors files of the chunks under folder/chunks into
/// folder/vat_errors.bin. Throws InputError naming a chunk without one.
void gather_vat_errors(const std::string& folder);

/// True when `folder` holds merged VAT frames not yet made into textures.
bool has_vat_frames(const std::string& folder);

/// The VAT files of `o`'s clip of `ch` (every frame of its grid, which
/// folder's .vatframe files must hold) written into `folder` as a
/// one-machine bake writes them, then the .vatframe files and the errors
/// file removed. Throws InputError (a frame missing, a file of the wrong
/// size) and what the VAT sink throws.
void assemble_vat(const std::string& folder, const Character& ch, const BakeOptions& o);

}  // namespace volskin
