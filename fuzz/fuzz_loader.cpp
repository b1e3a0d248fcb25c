// libFuzzer target: any bytes through the glTF loader and validation, then
// one skinned, corrected and measured frame. Build with -DVOLSKIN_FUZZ=ON
// (clang); run e.g. build-fuzz/bin/volskin_fuzz_loader -max_total_time=600 corpus/
#include <cstddef>
#include <cstdint>
#include <string>

#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const volskin::Character ch = volskin::load_character_from_memory(bytes, "/nonexistent/fuzz.glb");
    const volskin::Topology topo = volskin::build_topology(ch, {.close_holes = true});
    volskin::CorrectionOptions co;
    const volskin::VolumeCorrector corrector(ch, topo, co);
    volskin::FrameEvaluator eval(ch, topo, &corrector, {.oracle = true});
    volskin::FrameRow row;
    const volskin::Clip* clip = ch.clips.empty() ? nullptr : &ch.clips[0];
    eval.evaluate(clip, clip ? 0.5 * (clip->start + clip->end) : 0.0, row);
  } catch (const volskin::InputError& e) {
    // A clean refusal is the expected outcome for most inputs: one short line
    // that starts with the file's name (issue 12), else a finding.
    const std::string m = e.what();
    if (m.rfind("/nonexistent/fuzz.glb", 0) != 0 || m.find('\n') != std::string::npos || m.size() > 600)
      __builtin_trap();
  }
  return 0;
}
