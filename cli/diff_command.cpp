// `volskin diff A B`: compare two bakes, reports or frames; exit as diff(1).
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "volskin/diff.h"
#include "volskin/html_report.h"

namespace cli {
namespace {

struct DiffArgs {
  std::string a, b, csv, html;
  volskin::DiffOptions options;
  bool quiet = false;
};

}  // namespace

void print_diff(const volskin::DiffResult& r, const volskin::DiffOptions& opt) {
  for (const auto& d : r.differences) std::printf("differs: %s\n", d.c_str());
  if (!r.frames.empty()) {
    const volskin::FrameDiff& w = r.frames[r.worst_frame];
    std::printf("%zu frame%s compared (A: %s; B: %s), paired %s; worst frame %zu", r.frames.size(),
                r.frames.size() == 1 ? "" : "s", r.a_kind.c_str(), r.b_kind.c_str(), r.pairing.c_str(), w.frame);
    if (w.frame_b != w.frame) std::printf(" (B's frame %zu, at %.6g s)", w.frame_b, w.time);
    std::printf(": ");
    if (!r.positions_compared) std::printf("positions not compared (%s)", r.not_compared.c_str());
    else if (!w.problem.empty()) std::printf("%s", w.problem.c_str());
    else std::printf("max distance %.3g (allowed %.3g), rms %.3g", w.max_distance, w.allowed_distance, w.rms_distance);
    if (r.volumes_compared && !std::isnan(w.volume_difference)) std::printf(", volume difference %.3g", w.volume_difference);
    else std::printf(", volumes not compared (%s)", r.volumes_compared ? "none in this frame" : "no closed part on both sides");
    if (!std::isnan(w.drift_difference)) std::printf(", drift difference %.3g", w.drift_difference);
    std::printf("\n");
  }
  if (!std::isnan(r.max_extent))
    std::printf("extent of A's frames (bounding-box diagonal): %.6g\n", r.max_extent);
  std::printf("%s (tolerances: position %g", r.within_tolerance ? "within tolerance" : "DIFFERENT", opt.tolerance_position);
  if (opt.tolerance_position_relative > 0) std::printf(" or %g x extent", opt.tolerance_position_relative);
  std::printf(", volume %g relative)\n", opt.tolerance_volume);
}

void add_tolerance_options(CLI::App* app, volskin::DiffOptions& o) {
  app->add_option("--tolerance-position", o.tolerance_position,
                  "Largest vertex distance allowed, in scene units (default 1e-6)");
  app->add_option("--tolerance-position-relative", o.tolerance_position_relative,
                  "Or this fraction of the frame's extent (bounding-box diagonal), whichever allows more; about 1e-7 "
                  "compares float32 (glb, rig) with OBJ (default 0)");
  app->add_option("--tolerance-volume", o.tolerance_volume, "Largest relative volume difference allowed (default 1e-6)");
}

Command add_diff(CLI::App& app) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* diff = app.add_subcommand(
      "diff", "Compare two bakes (folders of OBJ/glb frames, a rig or VAT textures, with volume.csv), two reports,\n"
              "two frame files or two rigs (replayed at the baked frame times).\n"
              "Exit code as diff(1): 0 within tolerance, 1 differs, 2 trouble");
  diff->add_option("A", args->a, "First bake folder, report (.csv) or frame file")->required();
  diff->add_option("B", args->b, "Second bake folder, report (.csv) or frame file")->required();
  add_tolerance_options(diff, args->options);
  diff->add_option("--csv", args->csv, "Write the per-frame table to this CSV file");
  diff->add_option("--html", args->html,
                   "Write the HTML page of the diff (verdict, per-frame distance against the tolerance, the worst "
                   "frame in 3D) to this file; self-contained, for a CI job to keep as an artefact");
  diff->add_flag("-q,--quiet", args->quiet, "Print nothing; the exit code tells");
  return [args] {
    const volskin::DiffResult r = volskin::diff_bakes(args->a, args->b, args->options);
    if (!args->csv.empty()) volskin::write_diff_csv(args->csv, r);
    if (!args->html.empty()) volskin::write_diff_report(args->html, r, args->options, args->a, args->b);
    if (!args->quiet) print_diff(r, args->options);
    return r.within_tolerance ? 0 : 1;
  };
}

}  // namespace cli
