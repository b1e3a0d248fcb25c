// --format vat: vertex animation textures of the whole clip. A farm's tasks
// write each frame quantized as the textures store it (farm_vat), from
// which the merge writes the textures, mesh.glb and vat.json.
#include "formats/frame_source.h"
#include "formats/registry.h"
#include "formats/vat/farm_vat.h"
#include "formats/vat/vat_reader.h"
#include "formats/vat/vat_sink.h"
#include "output/bake_folder.h"
#include "volskin/bake.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

// A vertex animation texture bake: frames as an engine reconstructs them.
class VatFrames : public FrameSource {
public:
  explicit VatFrames(VatBake bake) : bake_(std::move(bake)) {}
  std::vector<size_t> frames() const override {
    std::vector<size_t> ks(bake_.layout.frames);
    for (size_t k = 0; k < ks.size(); ++k) ks[k] = k;
    return ks;
  }
  ObjMesh read(size_t k) const override { return read_vat_frame(bake_, k); }
  std::string describe() const override { return "vertex animation texture frames"; }

private:
  VatBake bake_;
};

std::unique_ptr<FrameSource> open_vat_folder(const std::string& dir, const Side&) {
  if (!is_vat_folder(dir)) return nullptr;
  if (!list_frame_files(dir, {".obj", ".glb"}).empty())
    throw InputError(dir, "", "holds both vat.json and frame files: two bakes in one folder");
  return std::make_unique<VatFrames>(open_vat_bake(dir));
}

bool writes_vat_file(const std::string& name, const Character&) {
  for (const char* f : {kVatPositionsFileName, kVatNormalsFileName, kVatMeshFileName, kVatDescriptionFileName})
    if (name == f) return true;
  return false;
}

void assemble_vat_folder(const std::string& folder, const Character& ch, const BakeOptions& o, size_t, size_t) {
  assemble_vat(folder, ch, o);  // the clip's every frame
}

void check_vat_options(const BakeOptions& o) {
  if (o.vat.max_width == 0) throw OptionError("vat.max_width", "must be at least 1");
}

}  // namespace

extern const FormatDescriptor kVatFormat{
    .name = "vat",
    .format = OutputFormat::Vat,
    .help = "vertex animation textures for game engines: positions.exr, normals.exr, mesh.glb, vat.json",
    .frames = FrameRule::WholeClip,
    .frames_refusal = "a vertex animation texture holds the whole clip: bake --format vat without a frame selection",
    .needs_document = true,
    .part_file = ".vatframe",
    .make_sink = make_vat_sink,
    .make_part_sink = make_vat_frame_sink,
    .has_parts = has_vat_frames,
    .gather_parts = gather_vat_errors,
    .assemble = assemble_vat_folder,
    .writes_file = writes_vat_file,
    .open_folder = open_vat_folder,
    .open_order = 0,  // before the frame files: a folder with both is refused
    .check_options = check_vat_options,
};

}  // namespace volskin
