// Bakes a rigged glTF character and hands each finished frame to a callback,
// in frame order, as the worker threads finish them: here it prints the
// frame's bounding box; a game tool would upload the positions instead.
//   stream_frames CHARACTER.gltf [FRAMES]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "volskin/volskin.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: stream_frames CHARACTER.gltf [FRAMES]\n");
    return 2;
  }
  try {
    const volskin::Character character = volskin::load_character(argv[1]);
    const size_t vertices = character.vertex_count();
    volskin::BakeOptions options;
    if (argc == 3) options.last_frame = std::stoul(argv[2]) - 1;
    size_t frames = 0;
    const volskin::BakeSummary summary =
        volskin::bake_to_memory(character, options, [&](const volskin::FrameView& frame) {
          double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
          for (size_t v = 0; v < vertices; ++v)
            for (int a = 0; a < 3; ++a) {
              lo[a] = std::min(lo[a], frame.positions[v * 3 + a]);
              hi[a] = std::max(hi[a], frame.positions[v * 3 + a]);
            }
          std::printf("frame %zu time %.4f vertices %zu box [%.4f %.4f %.4f] - [%.4f %.4f %.4f]\n", frame.index,
                      frame.time, vertices, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
          ++frames;
        });
    std::printf("streamed %zu of %zu frames; max |corrected_drift| %.3e\n", frames, summary.frames,
                summary.max_abs_drift);
    return frames == summary.frames ? 0 : 1;
  } catch (const volskin::Error& e) {
    std::fprintf(stderr, "stream_frames: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {  // std::stoul
    std::fprintf(stderr, "stream_frames: bad FRAMES: %s\n", e.what());
    return 2;
  }
}
