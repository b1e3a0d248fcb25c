// volskin command line: parses arguments, calls the library, prints.
// Exit codes: 0 success, 2 bad input or usage, 1 internal error.
#include <unistd.h>

#include <tiny_gltf.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "volskin/bake.h"
#include "volskin/diff.h"
#include "volskin/file_util.h"
#include "volskin/errors.h"
#include "volskin/gltf_reader.h"
#include "volskin/info.h"
#include "volskin/topology.h"

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) { g_cancel = true; }

struct Progress {
  bool enabled = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last{};
  void operator()(size_t done, size_t total) {
    if (!enabled) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - last < std::chrono::milliseconds(100)) return;
    last = now;
    const double secs = std::chrono::duration<double>(now - start).count();
    std::fprintf(stderr, "\r  frame %zu/%zu  %.1f frames/s ", done, total, secs > 0 ? double(done) / secs : 0.0);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
};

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

void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
}

int run(int argc, char** argv) {
  CLI::App app{"volskin: constant-volume baking of skinned glTF 2.0 characters"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "volskin 0.1.0");

  volskin::BakeOptions bo;
  std::string bake_input, format = "obj", oracle = "on";
  bool quiet = false;
  CLI::App* bake = app.add_subcommand("bake", "Skin every sampled frame, write it and report its volume");
  bake->add_option("INPUT", bake_input, "Rigged glTF 2.0 character (.gltf or .glb)")->required();
  bake->add_option("-o,--output", bo.output_dir, "Output folder (created; must be empty unless --force)");
  bake->add_option("--animation", bo.animation, "Animation to bake, by name or index (default: the first)");
  bake->add_option("--fps", bo.fps, "Frames per second of the sampling (default 30)");
  bake->add_option("--format", format,
                   "Output: obj (frame_NNNN.obj, exact doubles), glb (frame_NNNN.glb, float32), rig (one .glb: the input "
                   "rig with the correction as morph targets) or none (report only); default obj")
      ->check(CLI::IsMember({"obj", "glb", "rig", "none"}));
  std::string rig_storage = "sparse";
  bake->add_option("--rig-targets", rig_storage, "Rig morph targets: sparse, dense or smallest (default sparse)")
      ->check(CLI::IsMember({"sparse", "dense", "smallest"}));
  bake->add_option("--report", bo.report_path, "Volume report CSV (default OUTPUT/volume.csv)");
  bake->add_option("--oracle", oracle, "CGAL exact volume of every frame: on or off (default on)")
      ->check(CLI::IsMember({"on", "off"}));
  bake->add_option("--threads", bo.threads, "Worker threads (default: one per core)");
  std::string correction = "axis", weighting = "joint", reference = "scaled";
  bake->add_option("--correction", correction, "Volume correction: axis, normal or none (default axis)")
      ->check(CLI::IsMember({"axis", "normal", "none"}));
  bake->add_option("--weighting", weighting, "Who moves: uniform or joint (default joint)")
      ->check(CLI::IsMember({"uniform", "joint"}));
  bake->add_option("--p", bo.correction.p, "Joint weighting gamma = (1 - w_max^q)^p: exponent p (default 2)");
  bake->add_option("--q", bo.correction.q, "Joint weighting exponent q (default 2)");
  bake->add_option("--smooth", bo.correction.smooth_iterations,
                   "Laplacian smoothing iterations of gamma over the rest mesh (default 0)");
  bake->add_option("--max-change", bo.correction.max_change,
                   "Largest relative volume change corrected; beyond it the frame is left as skinned (default 0.5)");
  bake->add_option("--reference", reference,
                   "Volume held: scaled (bind volume scaled by joint scales; default), morphed (the same from the bind "
                   "mesh with the frame's morph weights), bind (constant), first-frame (frame 0's volume)")
      ->check(CLI::IsMember({"scaled", "morphed", "bind", "first-frame"}));
  bake->add_option("--report-components", bo.component_report_path, "CSV with one row per frame and closed component");
  bake->add_flag("--close-holes", bo.close_holes,
                 "Cap the boundary loops of nearly-closed parts with virtual triangles (CGAL hole filling) so their volume is kept");
  bake->add_flag("--strict", bo.strict, "Fail when a component is open instead of leaving it uncorrected");
  bake->add_flag("--force", bo.force, "Write into a non-empty output folder, replacing earlier frames");
  bake->add_flag("-q,--quiet", quiet, "No progress or summary");

  std::string check_golden;
  bake->add_option("--check", check_golden, "After baking, diff the output against this golden bake (exit 1 if it differs)");

  std::string diff_a, diff_b, diff_csv;
  volskin::DiffOptions diff_opt;
  CLI::App* diff = app.add_subcommand(
      "diff", "Compare two bakes (folders of OBJ/glb frames with volume.csv), two reports or two frame files.\n"
              "Exit code as diff(1): 0 within tolerance, 1 differs, 2 trouble");
  diff->add_option("A", diff_a, "First bake folder, report (.csv) or frame file")->required();
  diff->add_option("B", diff_b, "Second bake folder, report (.csv) or frame file")->required();
  diff->add_option("--tolerance-position", diff_opt.tolerance_position,
                   "Largest vertex distance allowed, in scene units (default 1e-6)");
  diff->add_option("--tolerance-volume", diff_opt.tolerance_volume,
                   "Largest relative volume difference allowed (default 1e-6)");
  diff->add_option("--csv", diff_csv, "Write the per-frame table to this CSV file");
  bool diff_quiet = false;
  diff->add_flag("-q,--quiet", diff_quiet, "Print nothing; the exit code tells");

  std::string info_input;
  bool info_fast = false;
  CLI::App* info = app.add_subcommand("info", "Describe a character: meshes, skins, animations, components");
  info->add_option("INPUT", info_input, "Rigged glTF 2.0 character (.gltf or .glb)")->required();
  info->add_flag("--no-exact", info_fast, "Skip CGAL's exact rest volumes");
  bool info_close = false;
  info->add_flag("--close-holes", info_close, "Cap nearly-closed parts as bake --close-holes does");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (diff->parsed()) {
    const volskin::DiffResult r = volskin::diff_bakes(diff_a, diff_b, diff_opt);
    if (!diff_csv.empty()) volskin::write_file_atomic(diff_csv, volskin::format_diff_csv(r));
    if (!diff_quiet) print_diff(r, diff_opt);
    return r.within_tolerance ? 0 : 1;
  }

  if (info->parsed()) {
    const volskin::Character ch = volskin::load_character(info_input);
    const volskin::Topology topo = volskin::build_topology(ch, info_close);
    std::cout << volskin::describe(ch, topo, !info_fast);
    return 0;
  }

  bo.format = format == "none"  ? volskin::OutputFormat::None
              : format == "glb" ? volskin::OutputFormat::Glb
              : format == "rig" ? volskin::OutputFormat::Rig
                                : volskin::OutputFormat::Obj;
  bo.rig_storage = rig_storage == "dense"      ? volskin::MorphStorage::Dense
                   : rig_storage == "smallest" ? volskin::MorphStorage::Smallest
                                               : volskin::MorphStorage::Sparse;
  bo.oracle = oracle == "on";
  bo.correction.method = correction == "axis"     ? volskin::CorrectionMethod::Axis
                         : correction == "normal" ? volskin::CorrectionMethod::Normal
                                                  : volskin::CorrectionMethod::None;
  bo.correction.weighting = weighting == "joint" ? volskin::Weighting::Joint : volskin::Weighting::Uniform;
  bo.reference = reference == "bind"          ? volskin::ReferenceVolume::Bind
                 : reference == "morphed"     ? volskin::ReferenceVolume::Morphed
                 : reference == "first-frame" ? volskin::ReferenceVolume::FirstFrame
                                              : volskin::ReferenceVolume::Scaled;
  tinygltf::Model model;
  volskin::read_gltf_model(bake_input, model);
  const volskin::Character ch = volskin::character_from_model(model, bake_input);
  bo.model = &model;
  bo.input_path = bake_input;
  // Ctrl-C stops between frames: every frame file is complete or absent.
  bo.cancel = &g_cancel;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Progress progress;
  progress.enabled = !quiet && ::isatty(STDERR_FILENO);
  const volskin::BakeSummary s =
      volskin::bake(ch, bo, [&](size_t done, size_t total) { progress(done, total); });
  if (!quiet) {
    print_warnings(s.warnings);
    char exact[64] = "";
    if (bo.oracle) std::snprintf(exact, sizeof exact, " (CGAL exact: %.3g)", s.max_abs_exact_drift);
    const std::string clip = s.clip_name.empty() ? "" : " of '" + s.clip_name + "'";
    std::printf("baked %zu frames%s in %.2f s: max |drift| skinned %.3g, corrected %.3g%s; report %s%s%s\n",
                s.frames, clip.c_str(), s.seconds, s.max_abs_skinned_drift, s.max_abs_drift, exact, s.report_path.c_str(),
                bo.format == volskin::OutputFormat::Rig    ? ", rig "
                : bo.format != volskin::OutputFormat::None ? ", frames in "
                                                           : "",
                bo.format == volskin::OutputFormat::Rig    ? s.rig_path.c_str()
                : bo.format != volskin::OutputFormat::None ? bo.output_dir.c_str()
                                                           : "");
  }
  if (!check_golden.empty()) {
    volskin::DiffOptions opt;
    const volskin::DiffResult r = volskin::diff_bakes(check_golden, bo.output_dir.empty() ? bo.report_path : bo.output_dir, opt);
    if (!quiet) print_diff(r, opt);
    return r.within_tolerance ? 0 : 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // For `diff`, 1 means "differs" (as diff(1)): any failure is trouble, 2.
  const bool diffing = argc > 1 && std::string(argv[1]) == "diff";
  try {
    return run(argc, argv);
  } catch (const volskin::InputError& e) {
    std::cerr << "volskin: error: " << e.what() << "\n";
    return 2;
  } catch (const volskin::Interrupted&) {
    std::cerr << "\nvolskin: interrupted; the frames written are complete, no report was written\n";
    return 130;
  } catch (const volskin::OutputError& e) {
    std::cerr << "volskin: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "volskin: internal error: out of memory\n";
    return diffing ? 2 : 1;
  } catch (const std::exception& e) {
    std::cerr << "volskin: internal error: " << e.what() << "\n";
    return diffing ? 2 : 1;
  }
}
