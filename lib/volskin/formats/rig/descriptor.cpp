// --format rig: one .glb, the input rig with the correction as morph
// targets, of one range of frames. A farm's tasks write each frame's
// bind-space deltas (farm_rig), from which the merge makes the rig.
#include <filesystem>

#include "formats/registry.h"
#include "formats/rig/farm_rig.h"
#include "formats/rig/rig_frames.h"
#include "formats/rig/rig_sink.h"
#include "volskin/character.h"

namespace volskin {
namespace {

bool writes_rig_file(const std::string& name, const Character& ch) {
  return name == std::filesystem::path(ch.source).stem().string() + ".glb";
}

void assemble_rig_folder(const std::string& folder, const Character& ch, const BakeOptions& o, size_t first,
                         size_t last) {
  assemble_rig(folder, ch, o, first, last);
}

void assemble_rig_clips(const std::vector<RigClipFolder>& clips, const Character& ch) {
  assemble_clips_rig(clips, ch);
}

}  // namespace

extern const FormatDescriptor kRigFormat{
    .name = "rig",
    .format = OutputFormat::Rig,
    .help = "one .glb: the input rig with the correction as morph targets",
    .frames = FrameRule::OneRange,
    .frames_refusal = "a rig holds the frames of one range: bake --format rig with FIRST:LAST, not a list",
    .needs_document = true,
    .own_axes = true,  // a root node carries them
    .part_file = ".rigdelta",
    .output_label = "rig",
    .clips_in_one_file = true,  // ClipsRig (clips_rig.h)
    .make_sink = make_rig_sink,
    .make_part_sink = make_rig_delta_sink,
    .has_parts = has_rig_deltas,
    .assemble = assemble_rig_folder,
    .assemble_clips = assemble_rig_clips,
    .writes_file = writes_rig_file,
    .open_folder = open_rig_folder,
    .open_order = 3,
};

}  // namespace volskin
