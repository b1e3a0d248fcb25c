// Loads a rigged glTF character, bakes its first 10 frames in memory (no file
// written) with volskin's default correction, and prints each frame's volume
// drift, V / V_target - 1, before and after the correction.
//   bake_drifts CHARACTER.gltf
#include <cstdio>

#include "volskin/volskin.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bake_drifts CHARACTER.gltf\n");
    return 2;
  }
  try {
    const volskin::Character character = volskin::load_character(argv[1]);
    volskin::BakeOptions options;
    options.in_memory = true;                    // the report comes back as a value
    options.format = volskin::OutputFormat::None;  // and no frame files
    options.last_frame = 9;                      // frames 0..9
    const volskin::BakeSummary summary = volskin::bake(character, options);
    std::printf("volskin %s: %zu frames of '%s'\n", volskin::kVersion, summary.frames, summary.clip_name.c_str());
    for (const volskin::FrameRow& row : summary.rows)
      std::printf("frame %zu time %.4f skinned_drift %+.6e corrected_drift %+.6e\n", row.frame, row.time,
                  row.skinned_drift, row.corrected_drift);
    std::printf("max |corrected_drift| %.3e\n", summary.max_abs_drift);
    return 0;
  } catch (const volskin::InputError& e) {  // a bad file or option: the caller's to fix
    std::fprintf(stderr, "bake_drifts: %s\n", e.what());
    return 2;
  } catch (const volskin::Error& e) {  // everything else volskin throws
    std::fprintf(stderr, "bake_drifts: error: %s\n", e.what());
    return 1;
  }
}
