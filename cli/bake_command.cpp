// `volskin bake`: options -> BakeOptions, progress on a terminal, warnings and
// the one-line summary, and --check against a golden bake.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "commands.h"
#include "volskin/bake.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

namespace cli {
namespace {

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

struct BakeArgs {
  volskin::BakeOptions options;
  std::string input, format = "obj", rig_storage = "sparse", oracle = "fast";
  std::string vat_encoding = "offset", vat_precision = "half", vat_normals = "on";
  std::string correction = "smooth", weighting = "joint", reference = "scaled", skinning = "cor", constraint = "part";
  std::string check_golden;
  bool quiet = false;
};

template <class E>
E pick(const std::string& name, const std::map<std::string, E>& names) {
  return names.at(name);  // CLI11 has checked the name
}

void to_options(BakeArgs& a) {
  volskin::BakeOptions& o = a.options;
  using volskin::OutputFormat, volskin::MorphStorage, volskin::CorrectionMethod, volskin::Weighting,
      volskin::ReferenceVolume;
  o.format = pick<OutputFormat>(a.format, {{"obj", OutputFormat::Obj}, {"glb", OutputFormat::Glb},
                                           {"rig", OutputFormat::Rig}, {"none", OutputFormat::None},
                                           {"vat", OutputFormat::Vat}});
  o.vat.encoding = pick<volskin::VatEncoding>(
      a.vat_encoding, {{"offset", volskin::VatEncoding::Offset}, {"absolute", volskin::VatEncoding::Absolute}});
  o.vat.precision = pick<volskin::ExrPrecision>(
      a.vat_precision, {{"half", volskin::ExrPrecision::Half}, {"float", volskin::ExrPrecision::Float}});
  o.vat.normals = a.vat_normals == "on";
  o.rig_storage = pick<MorphStorage>(a.rig_storage, {{"sparse", MorphStorage::Sparse},
                                                     {"dense", MorphStorage::Dense},
                                                     {"smallest", MorphStorage::Smallest}});
  o.exact_check = pick<volskin::ExactCheck>(a.oracle, {{"fast", volskin::ExactCheck::Fast},
                                                       {"on", volskin::ExactCheck::Fast},
                                                       {"cgal", volskin::ExactCheck::Cgal},
                                                       {"off", volskin::ExactCheck::Off}});
  o.correction.method = pick<CorrectionMethod>(
      a.correction, {{"axis", CorrectionMethod::Axis}, {"normal", CorrectionMethod::Normal},
                     {"smooth", CorrectionMethod::Smooth}, {"none", CorrectionMethod::None}});
  o.correction.constraint = pick<volskin::VolumeConstraint>(
      a.constraint, {{"part", volskin::VolumeConstraint::Part}, {"region", volskin::VolumeConstraint::Region}});
  o.skinning.method = pick<volskin::SkinningMethod>(a.skinning, {{"lbs", volskin::SkinningMethod::Lbs},
                                                                 {"dqs", volskin::SkinningMethod::Dqs},
                                                                 {"cor", volskin::SkinningMethod::Cor}});
  o.correction.weighting = pick<Weighting>(a.weighting, {{"joint", Weighting::Joint},
                                                         {"uniform", Weighting::Uniform},
                                                         {"attribute", Weighting::Attribute},
                                                         {"joint*attribute", Weighting::JointTimesAttribute}});
  o.reference = pick<ReferenceVolume>(a.reference, {{"scaled", ReferenceVolume::Scaled},
                                                    {"morphed", ReferenceVolume::Morphed},
                                                    {"bind", ReferenceVolume::Bind},
                                                    {"first-frame", ReferenceVolume::FirstFrame}});
}

// Work limits: far beyond real characters, they stop a small file from asking
// for hours, gigabytes or terabytes; beyond one the bake is refused (exit 2).
void add_limit_options(CLI::App* bake, volskin::BakeOptions& o) {
  bake->add_option("--max-frames", o.max_frames, "Refuse to sample more frames than this (default 30000: 16'40\" at 30 fps)");
  bake->add_option("--max-vertex-frames", o.max_vertex_frames,
                   "Refuse more vertices x frames than this (default 4294967296 = 2^32)");
  bake->add_option("--max-output-bytes", o.max_output_bytes,
                   "Refuse a bake whose files would take more bytes than this, as estimated first (default 2^40 = 1 TiB; "
                   "they must also fit the free space)");
  bake->add_option("--max-instancing", o.max_instancing,
                   "Refuse to skin more than this many vertices per vertex the file holds (a mesh shared by several "
                   "skinned nodes is skinned once per node; default 16)");
}

void add_options(CLI::App* bake, BakeArgs& a) {
  volskin::BakeOptions& o = a.options;
  bake->add_option("INPUT", a.input, "Rigged glTF 2.0 character (.gltf or .glb)")->required();
  bake->add_option("-o,--output", o.output_dir, "Output folder (created; must be empty unless --force)");
  bake->add_option("--animation", o.animation, "Animation to bake, by name or index (default: the first)");
  bake->add_option("--fps", o.fps, "Frames per second of the sampling (default 30)");
  bake->add_option("--format", a.format,
                   "Output: obj (frame_NNNN.obj, exact doubles), glb (frame_NNNN.glb, float32), rig (one .glb: the input "
                   "rig with the correction as morph targets), vat (vertex animation textures for game engines: "
                   "positions.exr, normals.exr, mesh.glb, vat.json) or none (report only); default obj")
      ->check(CLI::IsMember({"obj", "glb", "rig", "vat", "none"}));
  bake->add_option("--vat-encoding", a.vat_encoding,
                   "vat texels: offset (from the rest position in mesh.glb; default) or absolute (the position)")
      ->check(CLI::IsMember({"offset", "absolute"}));
  bake->add_option("--vat-precision", a.vat_precision, "vat textures: half (RGBA Half; default) or float")
      ->check(CLI::IsMember({"half", "float"}));
  bake->add_option("--vat-normals", a.vat_normals, "vat: write normals.exr (on, default) or leave it out (none)")
      ->check(CLI::IsMember({"on", "none"}));
  bake->add_option("--vat-max-width", o.vat.max_width, "vat: texels a row at most (default 4096)");
  bake->add_flag("--vat-power-of-two", o.vat.power_of_two, "vat: pad the textures' width and height to powers of two");
  bake->add_option("--rig-targets", a.rig_storage, "Rig morph targets: sparse, dense or smallest (default sparse)")
      ->check(CLI::IsMember({"sparse", "dense", "smallest"}));
  bake->add_option("--report", o.report_path, "Volume report CSV (default OUTPUT/volume.csv)");
  bake->add_option("--oracle", a.oracle,
                   "Exact volume of every frame: fast (default; CGAL re-checks the first, last and worst frames), "
                   "cgal (CGAL on every frame, slow), off; on = fast")
      ->check(CLI::IsMember({"fast", "on", "cgal", "off"}));
  bake->add_option("--threads", o.threads, "Worker threads (default: one per core)");
  bake->add_option("--skinning", a.skinning,
                   "Base skinning under the correction: lbs (glTF's linear blend), dqs (dual quaternions) or cor "
                   "(optimized centres of rotation; default)")
      ->check(CLI::IsMember({"lbs", "dqs", "cor"}));
  bake->add_option("--correction", a.correction, "Volume correction: smooth (default), axis, normal or none")
      ->check(CLI::IsMember({"smooth", "axis", "normal", "none"}));
  bake->add_option("--mu", o.correction.mu, "Smooth correction: weight of the Laplacian smoothness term (default 10)");
  bake->add_option("--normal-smoothing", o.correction.normal_smoothing,
                   "Smooth correction: smoothing iterations of the displacement directions (default 0)");
  bake->add_option("--constraint", a.constraint,
                   "Smooth correction: one volume constraint per closed part, or per joint region of a part "
                   "(region: volume lost at a joint is restored at that joint); default part")
      ->check(CLI::IsMember({"part", "region"}));
  bake->add_option("--weighting", a.weighting,
                   "Who moves: joint (gamma = (1 - w_max^q)^p; default), uniform, attribute (painted per vertex, "
                   "--gamma-attribute) or joint*attribute (both)")
      ->check(CLI::IsMember({"uniform", "joint", "attribute", "joint*attribute"}));
  bake->add_option("--gamma-attribute", o.correction.gamma_attribute,
                   "The painted weight: a vertex attribute (default _VOLSKIN_GAMMA) or a channel of one (COLOR_0.r); "
                   "with --weighting attribute or joint*attribute");
  bake->add_option("--p", o.correction.p, "Joint weighting gamma = (1 - w_max^q)^p: exponent p (default 2)");
  bake->add_option("--q", o.correction.q, "Joint weighting exponent q (default 2)");
  bake->add_option("--smooth", o.correction.smooth_iterations,
                   "Laplacian smoothing iterations of gamma over the rest mesh (default 0)");
  bake->add_option("--max-change", o.correction.max_change,
                   "Largest relative volume change corrected; beyond it the frame is left as skinned (default 0.5)");
  bake->add_option("--reference", a.reference,
                   "Volume held: scaled (bind volume scaled by joint scales; default), morphed (the same from the bind "
                   "mesh with the frame's morph weights), bind (constant), first-frame (frame 0's volume)")
      ->check(CLI::IsMember({"scaled", "morphed", "bind", "first-frame"}));
  bake->add_option("--report-components", o.component_report_path, "CSV with one row per frame and closed component");
  bake->add_flag("--close-holes", o.close_holes,
                 "Cap the boundary loops of nearly-closed parts with virtual triangles (CGAL hole filling) so their volume is kept");
  bake->add_flag("--quality", o.quality,
                 "Shape measures per frame as extra volume.csv columns: share, idle, roughness, tangential, "
                 "new_inversions, pop, max_displacement_ratio (README: definitions); costs about a second evaluation "
                 "per frame");
  bake->add_flag("--strict", o.strict, "Fail when a component is open instead of leaving it uncorrected");
  bake->add_flag("--force", o.force, "Write into a non-empty output folder, replacing earlier frames");
  bake->add_flag("-q,--quiet", a.quiet, "No progress or summary");
  bake->add_option("--check", a.check_golden, "After baking, diff the output against this golden bake (exit 1 if it differs)");
  add_limit_options(bake, o);
}

void print_summary(const BakeArgs& a, const volskin::BakeSummary& s) {
  for (const auto& w : s.warnings) std::cerr << "warning: " << w << "\n";
  // Open or zero-volume parts only: no drift is defined, and 0 would mislead.
  auto drift = [&](double d) {
    char buf[32] = "undefined";
    if (s.drift_defined) std::snprintf(buf, sizeof buf, "%.3g", d);
    return std::string(buf);
  };
  std::string exact;
  char num[96];
  if (a.options.exact_check != volskin::ExactCheck::Off) {
    exact = " (exact: " + drift(s.max_abs_exact_drift);
    if (a.options.exact_check == volskin::ExactCheck::Cgal) exact += ", by CGAL";
    for (size_t i = 0; i < s.cgal_checked_frames.size(); ++i)
      exact += (i ? ", " : "; CGAL agrees on frames ") + std::to_string(s.cgal_checked_frames[i]);
    exact += ")";
  }
  // Worth saying when it is a noticeable share of the run.
  std::string took;
  if (s.exact_seconds > 0.2 * s.seconds) {
    std::snprintf(num, sizeof num, "; the exact check took %.2f s of it", s.exact_seconds);
    took = num;
    if (!s.cgal_checked_frames.empty()) {
      std::snprintf(num, sizeof num, " (CGAL's check of %zu frames %.2f s)", s.cgal_checked_frames.size(),
                    s.cgal_check_seconds);
      took += num;
    }
  }
  const std::string clip = s.clip_name.empty() ? "" : " of '" + s.clip_name + "'";
  const bool rig = a.options.format == volskin::OutputFormat::Rig;
  const bool frames = a.options.format != volskin::OutputFormat::None;
  std::printf("baked %zu frames%s in %.2f s: max |drift| skinned %s, corrected %s%s; report %s%s%s%s\n", s.frames,
              clip.c_str(), s.seconds, drift(s.max_abs_skinned_drift).c_str(), drift(s.max_abs_drift).c_str(),
              exact.c_str(), s.report_path.c_str(),
              rig ? ", rig " : frames ? ", frames in " : "", frames ? s.output.c_str() : "", took.c_str());
}

int run_bake(BakeArgs& a, const std::atomic<bool>& cancel) {
  to_options(a);
  const volskin::Character ch = volskin::load_character(a.input);
  // A signal during loading is seen here at the latest (bake() looks again).
  if (cancel) throw volskin::Interrupted("interrupted");
  a.options.cancel = &cancel;
  Progress progress;
  progress.enabled = !a.quiet && ::isatty(STDERR_FILENO);
  const volskin::BakeSummary s =
      volskin::bake(ch, a.options, [&](size_t done, size_t total) { progress(done, total); });
  if (!a.quiet) print_summary(a, s);
  if (a.check_golden.empty()) return 0;
  volskin::DiffOptions opt;
  const volskin::DiffResult r =
      volskin::diff_bakes(a.check_golden, a.options.output_dir.empty() ? a.options.report_path : a.options.output_dir, opt);
  if (!a.quiet) print_diff(r, opt);
  return r.within_tolerance ? 0 : 1;
}

}  // namespace

std::string flag_for_option(const std::string& option) {
  static const std::map<std::string, std::string> flags = {
      {"fps", "--fps"},
      {"output_dir", "-o"},
      {"correction.p/q", "--p/--q"},
      {"correction.smooth_iterations", "--smooth"},
      {"correction.max_change", "--max-change"},
      {"correction.mu", "--mu"},
      {"skinning.cor_sigma", "--cor-sigma"},
      {"skinning.cor_subdivision", "--cor-subdivision"},
      {"vat.max_width", "--vat-max-width"},
      {"max_frames", "--max-frames"},
      {"max_vertex_frames", "--max-vertex-frames"},
      {"max_output_bytes", "--max-output-bytes"},
      {"max_instancing", "--max-instancing"},
  };
  const auto it = flags.find(option);
  return it == flags.end() ? option : it->second;
}

Command add_bake(CLI::App& app, const std::atomic<bool>& cancel) {
  auto args = std::make_shared<BakeArgs>();
  CLI::App* bake = app.add_subcommand("bake", "Skin every sampled frame, write it and report its volume");
  add_options(bake, *args);
  return [args, &cancel] { return run_bake(*args, cancel); };
}

}  // namespace cli
