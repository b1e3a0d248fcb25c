// A chunk's frame files checked before a merge moves any of them: each read
// as `diff` reads it (OBJ, glb) or as the merge will (rig deltas, VAT data),
// every number finite, all of one kind and size.
#pragma once

#include <map>
#include <string>

namespace volskin {

/// Throws InputError naming the file when a frame of `files` (frame files by
/// index, of any chunk) cannot be read, holds a value that is not finite (or,
/// for rig deltas and VAT data, beyond float32), is of another extension than
/// the first, or has another vertex count or size than the first.
void check_chunk_frames(const std::map<size_t, std::string>& files);

}  // namespace volskin
