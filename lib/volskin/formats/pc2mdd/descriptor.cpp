// --format pc2 and --format mdd: one point cache of the whole character and
// the mesh it applies to, of one range of frames; not yet baked on a farm.
#include "formats/pc2mdd/diff_point_cache.h"
#include "formats/registry.h"
#include "formats/pc2mdd/point_cache_sink.h"

namespace volskin {
namespace {

bool writes_point_cache_file(const std::string& name, const Character&) {
  return name == kPointCacheMeshFileName || name == kPc2FileName || name == kMddFileName ||
         name == "materials.mtl" || name.rfind("texture_", 0) == 0;
}

std::unique_ptr<FrameSource> open_point_cache_folder(const std::string& dir, const Side& side) {
  return open_point_cache(dir, side.report);
}

constexpr const char* kRangeRefusal =
    "a point cache holds the frames of one range: bake --format pc2/mdd with FIRST:LAST, not a list";
constexpr const char* kFarmRefusal =
    "a point cache is one file of every frame, not yet assembled from a plan's tasks: bake --format pc2/mdd without plan";

}  // namespace

extern const FormatDescriptor kPc2Format{
    .name = "pc2",
    .format = OutputFormat::Pc2,
    .help = "a point cache mesh.pc2, little-endian, of the whole character for Blender's Mesh Cache modifier, 3ds "
            "Max, Cinema 4D, Houdini, and the rest pose it applies to, mesh.obj",
    .frames = FrameRule::OneRange,
    .frames_refusal = kRangeRefusal,
    .farm_refusal = kFarmRefusal,
    .make_sink = make_point_cache_sink,
    .writes_file = writes_point_cache_file,
    .open_folder = open_point_cache_folder,
    .open_order = 2,
};

extern const FormatDescriptor kMddFormat{
    .name = "mdd",
    .format = OutputFormat::Mdd,
    .help = "the same as mesh.mdd, big-endian, for LightWave, Blender and the others",
    .frames = FrameRule::OneRange,
    .frames_refusal = kRangeRefusal,
    .farm_refusal = kFarmRefusal,
    .make_sink = make_point_cache_sink,
    .writes_file = writes_point_cache_file,
    .open_folder = open_point_cache_folder,
    .open_order = 2,
};

}  // namespace volskin
