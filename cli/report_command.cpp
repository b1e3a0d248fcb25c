// `volskin report BAKE_DIR`: the HTML page of a finished bake (the library writes it).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "commands.h"
#include "volskin/gltf.h"
#include "volskin/html_report.h"

namespace fs = std::filesystem;

namespace cli {
namespace {

struct ReportArgs {
  std::string dir, output, input, animation, reference = "scaled";
  bool close_holes = true, quiet = false;
  size_t viewer_frames = 120;
};

}  // namespace

Command add_report(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* report = app.add_subcommand(
      "report", "Write one self-contained HTML page of a bake (drift plot, shape measures, 3D viewer):\n"
                "it opens from the file system, with no server or network");
  report->add_option("BAKE_DIR", args->dir, "The bake folder (volume.csv and its frames, rig or VAT textures)")
      ->required();
  report->add_option("-o,--output", args->output, "The page (default BAKE_DIR/report.html)");
  report->add_option("--input", args->input,
                     "The baked character: plain LBS (the drift's baseline and the viewer's left pane) is computed "
                     "from it, since the bake folder holds only the corrected shapes");
  report->add_option("--animation", args->animation, "The clip baked, by name or index (default: the first)");
  report->add_option("--reference", args->reference, "The bake's --reference, for plain LBS's drift (default scaled)")
      ->check(CLI::IsMember({"scaled", "morphed", "bind", "first-frame"}));
  report->add_flag("--close-holes,!--no-close-holes", args->close_holes, "As the bake's (default on)");
  report->add_option("--viewer-frames", args->viewer_frames, "Frames embedded for the viewer, evenly picked (default 120)");
  report->add_flag("-q,--quiet", args->quiet, "Print nothing");
  return [args] {
    std::optional<volskin::Character> ch;
    if (!args->input.empty()) ch = volskin::load_character(args->input);
    volskin::BakeReportInput in;
    in.bake_dir = args->dir;
    in.character = ch ? &*ch : nullptr;
    in.animation = args->animation;
    in.reference = std::map<std::string, volskin::ReferenceVolume>{
        {"scaled", volskin::ReferenceVolume::Scaled}, {"morphed", volskin::ReferenceVolume::Morphed},
        {"bind", volskin::ReferenceVolume::Bind}, {"first-frame", volskin::ReferenceVolume::FirstFrame}}
                       .at(args->reference);
    in.close_holes = args->close_holes;
    in.max_viewer_frames = args->viewer_frames;
    const std::string out = args->output.empty() ? (fs::path(args->dir) / "report.html").string() : args->output;
    volskin::write_bake_report(out, in);
    if (!args->quiet) std::printf("report: %s (%ju bytes)\n", out.c_str(), uintmax_t(fs::file_size(out)));
    return 0;
  };
}

}  // namespace cli
