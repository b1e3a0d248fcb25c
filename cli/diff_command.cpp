// `volskin diff A B`: compare two bakes, reports or frames; exit as diff(1).
#include <cstdio>
#include <memory>

#include "commands.h"
#include "volskin/diff.h"

namespace cli {
namespace {

struct DiffArgs {
  std::string a, b, csv;
  volskin::DiffOptions options;
  bool quiet = false;
};

}  // namespace

void print_diff(const volskin::DiffResult& r, const volskin::DiffOptions& opt) {
  for (const auto& d : r.differences) std::printf("differs: %s\n", d.c_str());
  if (!r.frames.empty()) {
    const volskin::FrameDiff& w = r.frames[r.worst_frame];
    std::printf("%zu frames compared; worst frame %zu: max distance %.3g, rms %.3g, volume difference %.3g, drift "
                "difference %.3g\n",
                r.frames.size(), w.frame, w.max_distance, w.rms_distance, w.volume_difference, w.drift_difference);
  }
  std::printf("%s (tolerances: position %g, volume %g relative)\n",
              r.within_tolerance ? "within tolerance" : "DIFFERENT", opt.tolerance_position, opt.tolerance_volume);
}

Command add_diff(CLI::App& app) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* diff = app.add_subcommand(
      "diff", "Compare two bakes (folders of OBJ/glb frames or VAT textures with volume.csv), two reports or two frame "
              "files.\n"
              "Exit code as diff(1): 0 within tolerance, 1 differs, 2 trouble");
  diff->add_option("A", args->a, "First bake folder, report (.csv) or frame file")->required();
  diff->add_option("B", args->b, "Second bake folder, report (.csv) or frame file")->required();
  diff->add_option("--tolerance-position", args->options.tolerance_position,
                   "Largest vertex distance allowed, in scene units (default 1e-6)");
  diff->add_option("--tolerance-volume", args->options.tolerance_volume,
                   "Largest relative volume difference allowed (default 1e-6)");
  diff->add_option("--csv", args->csv, "Write the per-frame table to this CSV file");
  diff->add_flag("-q,--quiet", args->quiet, "Print nothing; the exit code tells");
  return [args] {
    const volskin::DiffResult r = volskin::diff_bakes(args->a, args->b, args->options);
    if (!args->csv.empty()) volskin::write_diff_csv(args->csv, r);
    if (!args->quiet) print_diff(r, args->options);
    return r.within_tolerance ? 0 : 1;
  };
}

}  // namespace cli
