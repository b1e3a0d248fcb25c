// --format obj: frame_NNNN.obj, exact doubles, any frames; a farm's chunks
// hold the frame files, which the merge moves up.
#include "formats/frame_files.h"
#include "formats/obj/obj_sink.h"
#include "formats/registry.h"
#include "output/bake_folder.h"
#include "output/frame_reader.h"

namespace volskin {
namespace {

bool writes_obj_file(const std::string& name, const Character&) {
  size_t k = 0;
  return parse_frame_file_name(name, k, {".obj"}) || name == "materials.mtl" || name.rfind("texture_", 0) == 0;
}

}  // namespace

extern const FormatDescriptor kObjFormat{
    .name = "obj",
    .format = OutputFormat::Obj,
    .help = "frame_NNNN.obj, exact doubles",
    .frame_file = ".obj",
    .frame_label = "OBJ",
    .read_frame = read_obj_frame,
    .open_file = open_frame_file,
    .make_sink = make_obj_sink,
    .writes_file = writes_obj_file,
    .open_folder = open_frame_files,
    .open_order = 1,
};

}  // namespace volskin
