// Sets a character up once (volskin::Baker: topology, corrector, base
// skinning) and bakes every clip of it into its own folder of OBJ frames at
// 10 fps, each clip a run of the same Baker.
//   bake_clips CHARACTER.gltf OUTPUT_DIR
#include <cstdio>
#include <string>

#include "volskin/volskin.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bake_clips CHARACTER.gltf OUTPUT_DIR\n");
    return 2;
  }
  try {
    const volskin::Character character = volskin::load_character(argv[1]);
    const volskin::Baker baker(character, volskin::ModelOptions{});  // the default correction
    std::printf("set up in %.3f s: %zu parts, %zu closed\n", baker.set_up().seconds, baker.set_up().parts,
                baker.set_up().closed_parts);
    for (size_t clip = 0; clip < character.clips.size(); ++clip) {
      volskin::FrameSelection frames;
      frames.animation = std::to_string(clip);  // by index: names may repeat or be empty
      frames.fps = 10;
      volskin::OutputOptions output;
      output.output_dir = std::string(argv[2]) + "/clip_" + std::to_string(clip);
      output.force = true;
      const volskin::BakeSummary s = baker.run(frames, output);
      std::printf("clip %s: %zu frames in %s, max |corrected_drift| %.3e\n", s.clip_name.c_str(), s.frames,
                  s.output.c_str(), s.max_abs_drift);
    }
    return 0;
  } catch (const volskin::InputError& e) {
    std::fprintf(stderr, "bake_clips: %s\n", e.what());
    return 2;
  } catch (const volskin::Error& e) {
    std::fprintf(stderr, "bake_clips: error: %s\n", e.what());
    return 1;
  }
}
