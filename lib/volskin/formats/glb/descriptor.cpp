// --format glb: frame_NNNN.glb, float32, any frames; a farm's chunks hold
// the frame files, which the merge moves up.
#include "diff/diff_side.h"
#include "formats/glb/glb_sink.h"
#include "formats/registry.h"
#include "output/bake_folder.h"

namespace volskin {
namespace {

bool writes_glb_file(const std::string& name, const Character&) {
  size_t k = 0;
  return parse_frame_file_name(name, k, {".glb"});
}

}  // namespace

extern const FormatDescriptor kGlbFormat{
    .name = "glb",
    .format = OutputFormat::Glb,
    .help = "frame_NNNN.glb, float32",
    .needs_document = true,
    .make_sink = make_glb_sink,
    .writes_file = writes_glb_file,
    .open_folder = open_frame_files,
    .open_order = 1,
};

}  // namespace volskin
