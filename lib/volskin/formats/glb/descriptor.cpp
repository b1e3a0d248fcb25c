// --format glb: frame_NNNN.glb, float32, any frames; a farm's chunks hold
// the frame files, which the merge moves up.
#include "formats/frame_files.h"
#include "formats/glb/glb_sink.h"
#include "formats/registry.h"
#include "formats/rig/rig_frames.h"
#include "output/bake_folder.h"
#include "output/frame_reader.h"

namespace volskin {
namespace {

bool writes_glb_file(const std::string& name, const Character&) {
  size_t k = 0;
  return parse_frame_file_name(name, k, {".glb"});
}

ObjMesh read_glb_frame(const std::string& path) { return read_gltf_mesh(path); }

}  // namespace

extern const FormatDescriptor kGlbFormat{
    .name = "glb",
    .format = OutputFormat::Glb,
    .help = "frame_NNNN.glb, float32",
    .needs_document = true,
    .frame_file = ".glb",
    .frame_file_alias = ".gltf",
    .frame_label = "glb",
    .read_frame = read_glb_frame,
    .open_file = open_gltf_file,  // a .glb given alone may be a rig: replayed
    .make_sink = make_glb_sink,
    .writes_file = writes_glb_file,
    .open_folder = open_frame_files,
    .open_order = 1,
};

}  // namespace volskin
