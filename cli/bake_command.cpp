// `volskin bake`: options -> BakeOptions, one bake per input and clip (several
// inputs and --animation all bake into subfolders), progress, warnings and
// the one-line summary, and --check against a golden bake.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "bake_args.h"
#include "bake_output.h"
#include "commands.h"
#include "volskin/bake.h"
#include "volskin/baker.h"
#include "volskin/clip_list.h"
#include "volskin/clips_rig.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"
#include "volskin/html_report.h"
#include "volskin/option_names.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;

namespace cli {
namespace {

// The value of an option's name (option_names.h); CLI11 has checked the name.
template <class E>
E pick(const std::string& name) {
  const E* value = volskin::find_option_value<E>(name);
  if (!value) throw volskin::InternalError("no option value named '" + name + "'");
  return *value;
}

size_t frame_number(const std::string& text, const std::string& spec) {
  size_t k = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), k);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw volskin::OptionError("frames", "'" + spec + "' is not FIRST:LAST (frame indices, inclusive), FIRST:, :LAST or K");
  return k;
}

// --frames FIRST:LAST (inclusive, grid indices), FIRST:, :LAST or K.
void parse_frames(const std::string& spec, volskin::BakeOptions& o) {
  if (spec.empty()) return;
  if (spec.find_first_of("-,") != std::string::npos) {  // a farm's frame spec: 1-10, 1-3,5,7-20:2
    o.frames = volskin::parse_frame_spec(spec);
    return;
  }
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) {
    o.first_frame = o.last_frame = frame_number(spec, spec);
    return;
  }
  if (colon > 0) o.first_frame = frame_number(spec.substr(0, colon), spec);
  if (colon + 1 < spec.size()) o.last_frame = frame_number(spec.substr(colon + 1), spec);
}

}  // namespace

void to_options(BakeArgs& a) {
  volskin::BakeOptions& o = a.options;
  o.format = volskin::output_format(a.format);
  o.axes.z_up = a.up == "z";
  o.vat.encoding = pick<volskin::VatEncoding>(a.vat_encoding);
  o.vat.precision = pick<volskin::ExrPrecision>(a.vat_precision);
  o.vat.normals = a.vat_normals == "on";
  o.rig_storage = pick<volskin::MorphStorage>(a.rig_storage);
  o.exact_check = pick<volskin::ExactCheck>(a.oracle);
  o.correction.method = pick<volskin::CorrectionMethod>(a.correction);
  o.correction.constraint = pick<volskin::VolumeConstraint>(a.constraint);
  o.skinning.method = pick<volskin::SkinningMethod>(a.skinning);
  o.correction.weighting = pick<volskin::Weighting>(a.weighting);
  o.reference = pick<volskin::ReferenceVolume>(a.reference);
  o.correction.follow_bend = a.bend == "on";
  o.skinning.cor_slide = a.cor_slide == "on";
  o.correction.spare_creases = a.creases == "spare";
  o.correction.contact = pick<volskin::ContactMode>(a.contact);
  o.rig_baked_clip_only = a.rig_clips == "baked";
  parse_frames(a.frames, o);
}

// Work limits: far beyond real characters, they stop a small file from asking
// for hours, gigabytes or terabytes; beyond one the bake is refused (exit 2).
static void add_limit_options(CLI::App* bake, volskin::BakeOptions& o) {
  bake->add_option("--max-frames", o.max_frames, "Refuse to sample more frames than this (default 30000: 16'40\" at 30 fps)");
  bake->add_option("--max-vertex-frames", o.max_vertex_frames,
                   "Refuse more vertices x frames than this (default 4294967296 = 2^32)");
  bake->add_option("--max-output-size", o.max_output_bytes,
                   "Refuse a bake whose files would take more than this, as estimated first: bytes, or with a suffix "
                   "K, M, G, T (powers of 1024), e.g. 200G (default 16G; they must also fit the free space)")
      ->transform(CLI::AsSizeValue(false));
  bake->add_option("--max-output-bytes", o.max_output_bytes, "The same as --max-output-size");
  bake->add_option("--max-vertices", o.max_vertices,
                   "Refuse to skin more vertices than this in all, checked from the file's counts before loading them "
                   "(a mesh shared by several skinned nodes counts once per node; default 16777216 = 2^24)");
  bake->add_option("--max-instancing", o.max_instancing,
                   "Refuse to skin more than this many vertices per vertex the file holds, once they are more than "
                   "65536 in all (a mesh shared by several skinned nodes is skinned once per node; default 16)");
}

void add_options(CLI::App* bake, BakeArgs& a) {
  volskin::BakeOptions& o = a.options;
  bake->add_option("INPUT", a.inputs,
                   "Rigged glTF 2.0 characters (.gltf or .glb); with several, each bakes into OUTPUT/<file stem>/")
      ->required();
  bake->add_option("-o,--output", o.output_dir,
                   "Output folder (REQUIRED; created; must be empty unless --force; may be left out only with "
                   "--format none --report FILE)");
  bake->add_option("--animation", o.animation,
                   "Animation to bake, by name or index (default: the first); 'all', or a list 'Walk,Run': each into "
                   "OUTPUT/<clip name>/ (--format rig: one rig of them all)");
  bake->add_option("--fps", o.fps, "Frames per second of the sampling (default 30)");
  bake->add_option("--frames", a.frames,
                   "Bake only frames FIRST:LAST of the grid k = 0..K (inclusive; FIRST:, :LAST or K), or a farm's list "
                   "(1-10, 1-3,5,7-20:2: ranges A-B, steps A-B:S); files and rows keep their grid index");
  // NaN is the library's "not given": refused here, as a time it selects nothing.
  const CLI::Validator number([](std::string& s) {
    return std::isnan(std::strtod(s.c_str(), nullptr)) ? std::string("is not a number of seconds") : std::string();
  }, "SECONDS");
  bake->add_option("--start", o.start_time, "Bake only the frames at or after this time, seconds")->check(number);
  bake->add_option("--end", o.end_time, "Bake only the frames at or before this time, seconds")->check(number);
  bake->add_option("--format", a.format, "Output: " + volskin::output_formats_help() + "; default obj")
      ->check(CLI::IsMember(volskin::output_format_names()));
  bake->add_option("--up", a.up,
                   "Up axis of the files: y (glTF's; default) or z ((x, y, z) -> (x, -z, y), as Blender's glTF importer "
                   "does); every format (the rig gets a root node); the report stays in the input's axes and units")
      ->check(CLI::IsMember({"y", "z"}));
  bake->add_option("--scale", a.options.axes.scale,
                   "Multiply the files' coordinates by S (finite, > 0; 100: metres to centimetres); every format (the "
                   "rig gets a root node); the report's volumes stay in the input's units");
  bake->add_option("--vat-encoding", a.vat_encoding,
                   "vat texels: offset (from the rest position in mesh.glb; default) or absolute (the position)")
      ->check(CLI::IsMember({"offset", "absolute"}));
  bake->add_option("--vat-precision", a.vat_precision, "vat textures: half (RGBA Half; default) or float")
      ->check(CLI::IsMember({"half", "float"}));
  bake->add_option("--vat-normals", a.vat_normals, "vat: write normals.exr (on, default) or leave it out (none)")
      ->check(CLI::IsMember({"on", "none"}));
  bake->add_option("--vat-max-width", o.vat.max_width, "vat: texels a row at most (default 4096)");
  bake->add_flag("--vat-power-of-two", o.vat.power_of_two, "vat: pad the textures' width and height to powers of two");
  bake->add_flag("--embed-images", o.embed_images,
                 "glb: embed the images in every frame (default: one copy of each, texture_<i>.<ext>, beside the "
                 "frames, which refer to it by a relative uri)");
  bake->add_option("--rig-targets", a.rig_storage, "Rig morph targets: sparse, dense or smallest (default sparse)")
      ->check(CLI::IsMember({"sparse", "dense", "smallest"}));
  bake->add_option("--rig-clips", a.rig_clips,
                   "Animations the rig keeps: all (default: the input's, only the baked one corrected) or baked")
      ->check(CLI::IsMember({"all", "baked"}));
  bake->add_option("--report", o.report_path, "Volume report CSV (default OUTPUT/volume.csv)");
  bake->add_option("--oracle", a.oracle,
                   "Exact volume of every frame: fast (default; CGAL re-checks the first, last and worst frames), "
                   "cgal (CGAL on every frame, slow), off; on = fast")
      ->check(CLI::IsMember({"fast", "on", "cgal", "off"}));
  bake->add_option("--threads", o.threads, "Worker threads (default: one per core)");
  bake->add_option("--skinning", a.skinning,
                   "Base skinning under the correction: lbs (glTF's linear blend; default), dqs (dual quaternions) or "
                   "cor (optimized centres of rotation; folds the backs of knees on real characters: docs/SHAPE.md)")
      ->check(CLI::IsMember({"lbs", "dqs", "cor"}));
  bake->add_option("--cor-sigma", o.skinning.cor_sigma,
                   "cor: width of the weight-similarity kernel of the centres of rotation (default 0.1)");
  bake->add_option("--cor-slide", a.cor_slide,
                   "cor: slide each centre along its bone to its vertex's level (default on; off: Le & Hodgins' centres)")
      ->check(CLI::IsMember({"on", "off"}));
  bake->add_option("--cor-subdivision", o.skinning.cor_subdivision,
                   "cor: subdivide rest triangles until their corner weights differ by less than this (default 0.1)");
  bake->add_option("--correction", a.correction, "Volume correction: smooth (default), axis, normal or none")
      ->check(CLI::IsMember({"smooth", "axis", "normal", "none"}));
  bake->add_option("--mu", o.correction.mu, "Smooth correction: weight of the Laplacian smoothness term (default 10)");
  bake->add_option("--normal-smoothing", o.correction.normal_smoothing,
                   "Smooth correction: smoothing iterations of the displacement directions (default 0)");
  bake->add_option("--constraint", a.constraint,
                   "Smooth correction: one volume constraint per closed part, or per joint region of a part "
                   "(region: volume lost at a joint is restored at that joint); default part")
      ->check(CLI::IsMember({"part", "region"}));
  bake->add_option("--bend", a.bend,
                   "Smooth correction: on scales each vertex's share by how much its two main joints bent in the frame "
                   "(1 - cos of their relative rotation), so a blended region that did not bend takes none; off "
                   "(default): the rest-time weighting alone")
      ->check(CLI::IsMember({"on", "off"}));
  bake->add_option("--creases", a.creases,
                   "Smooth correction: spare (default) scales each vertex's share by (its 1-ring area now / at "
                   "rest)^2 (at most 1), so the squeezed inside of a bend takes less and folds less; off: not")
      ->check(CLI::IsMember({"off", "spare"}));
  bake->add_option("--contact", a.contact,
                   "Smooth correction, where a bent elbow's or knee's two sides meet: spare (default) gives a vertex "
                   "nearing the plane bisecting its two main joints less of the correction (none a twentieth of a bone "
                   "closer than at rest), so the bulge does not go through the other side; plane also puts one that "
                   "crossed back on the plane before the volume is restored; off: neither")
      ->check(CLI::IsMember({"off", "spare", "plane"}));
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
  bake->add_flag("--close-holes,!--no-close-holes", o.close_holes,
                 "Cap the boundary loops of nearly-closed parts with virtual triangles (CGAL hole filling, never "
                 "written) so their volume is kept (default on; --no-close-holes leaves open parts uncorrected)");
  bake->add_flag("--quality", o.quality,
                 "Shape measures per frame as extra volume.csv columns: share, idle, roughness, tangential, "
                 "new_inversions, pop, max_displacement_ratio, misplaced, self_intersections, new_inversions_base (docs/SHAPE.md: definitions); costs about a second evaluation "
                 "per frame");
  bake->add_flag("--strict", o.strict, "Fail when a component is open instead of leaving it uncorrected");
  bake->add_flag("--force", o.force, "Write into a non-empty output folder, replacing earlier frames");
  bake->add_flag("--dry-run", o.dry_run,
                 "Print the frames, the parts corrected, the estimated bytes and time, and write nothing (no folder "
                 "is made); the limits are checked as for a bake");
  bake->add_flag("-q,--quiet", a.verbosity.quiet, "No progress or summary (-qq: no warnings either)");
  bake->add_flag("--quiet-warnings", a.verbosity.quiet_warnings, "No warnings");
  bake->add_option("--check", a.check_golden,
                   "Diff the output against this golden bake (checked before baking; exit 1 if it differs); "
                   "the --tolerance-* options apply");
  add_tolerance_options(bake, a.check);
  add_limit_options(bake, o);
}

namespace {

using volskin::folder_name;  // farm.h: the farm's plan names its folders alike
using volskin::clip_spec;

// One bake: a clip of one input into one folder.
struct Job {
  std::string clip;    // BakeOptions::animation
  std::string subdir;  // under the output folder (and the golden), "" for the folder itself
  std::string label;   // printed before its lines when there are several
};

std::vector<Job> plan_clips(const volskin::Character& ch, const std::string& animation, const std::string& input_label) {
  if (!volskin::names_several_clips(ch, animation) || ch.clips.empty()) return {{animation == "all" ? "" : animation, "", input_label}};
  std::vector<Job> jobs;
  std::set<std::string> used;
  for (size_t i : volskin::listed_clips(ch, animation))
    jobs.push_back({clip_spec(ch, i), folder_name(ch.clips[i].name, "animation_" + std::to_string(i), used),
                    input_label + "'" + volskin::clip_label(ch, i) + "': "});
  return jobs;
}

std::string under(const std::string& root, const std::string& a, const std::string& b) {
  fs::path p(root);
  if (!a.empty()) p /= a;
  if (!b.empty()) p /= b;
  return p.string();
}

// bake --html: the page of the bake just done, with its options, warnings and timings.
void write_html(const volskin::Character& ch, const BakeArgs& a, const volskin::BakeOptions& o,
                const volskin::BakeSummary& s, const std::string& label) {
  volskin::BakeReportInput in;
  in.bake_dir = o.output_dir;
  in.report_path = s.report_path;
  in.character = &ch;
  in.animation = o.animation;
  in.reference = o.reference;
  in.close_holes = o.close_holes;
  in.summary = &s;
  in.options = a.given;
  const std::string path = a.html.empty() ? (fs::path(o.output_dir) / "report.html").string() : a.html;
  volskin::write_bake_report(path, in);
  if (a.verbosity.summary()) std::printf("%sreport: %s\n", label.c_str(), path.c_str());
}

int check_job(const BakeArgs& a, const volskin::BakeOptions& o, const std::string& golden, const std::string& label) {
  if (golden.empty()) return 0;
  const volskin::DiffResult r = volskin::diff_bakes(golden, o.output_dir.empty() ? o.report_path : o.output_dir, a.check);
  if (a.verbosity.summary()) {
    if (!label.empty()) std::printf("%scheck against %s:\n", label.c_str(), golden.c_str());
    print_diff(r, a.check);
  }
  return r.within_tolerance ? 0 : 1;
}

void bake_job(const volskin::Baker& baker, const BakeArgs& a, volskin::BakeOptions o, const std::string& label) {
  const Verbosity& v = a.verbosity;
  if (o.dry_run) {
    print_dry_run(o, baker.run(o, o), v, label);
    return;
  }
  Progress progress(v.progress() && ::isatty(STDERR_FILENO), label);
  o.on_start = [&](const volskin::BakeSummary& s) {
    g_bake_writing = true;
    print_start(s, v);
    print_estimate(o, s, v, label);
  };
  // g_bake_writing stays set: a signal after the report is written must not
  // turn a finished bake into exit 130 (the next input's load then defers it).
  const volskin::BakeSummary s = baker.run(o, o, [&](size_t done, size_t total) { progress(done, total); });
  print_end(o, s, v, label);
  if (a.html_given) write_html(baker.character(), a, o, s, label);
}

// --format rig with several clips: one rig, each clip baked into its folder
// first, the rig written once all are, then the checks.
int bake_clips_rig(const volskin::Baker& baker, const BakeArgs& a, const std::vector<Job>& jobs,
                   const std::vector<std::string>& goldens, volskin::BakeOptions base) {
  volskin::ClipsRig rig(baker.character(), base);
  std::vector<volskin::BakeOptions> done;
  for (const Job& j : jobs) {
    done.push_back(rig.options_for(base, j.clip, j.subdir));
    bake_job(baker, a, done.back(), j.label);
  }
  const std::string path = rig.finish();
  if (a.verbosity.warnings())
    for (const std::string& w : rig.warnings()) std::cerr << "warning: " << w << "\n";
  if (a.verbosity.summary()) std::printf("rig of %zu clips: %s\n", jobs.size(), path.c_str());
  int worst = 0;
  for (size_t j = 0; j < jobs.size(); ++j) worst = std::max(worst, check_job(a, done[j], goldens[j], jobs[j].label));
  return worst;
}

// The bakes of one input: its clips, each golden checked before any bakes.
int bake_input(const BakeArgs& a, size_t i, const std::string& subdir, const std::string& input_label,
               const std::atomic<bool>& cancel) {
  const volskin::Character ch = volskin::load_character(a.inputs[i], {a.options.max_vertices, a.options.max_instancing});
  // A signal during loading is seen here at the latest (bake() looks again).
  if (cancel) throw volskin::Interrupted("interrupted");
  const std::vector<Job> jobs = plan_clips(ch, a.options.animation, input_label);
  std::vector<std::string> goldens;
  for (const Job& j : jobs) {
    goldens.push_back(a.check_golden.empty() ? "" : under(a.check_golden, subdir, j.subdir));
    if (!goldens.back().empty()) volskin::check_diff_input(goldens.back());
  }
  volskin::BakeOptions base = a.options;
  base.cancel = &cancel;
  if (!base.output_dir.empty()) base.output_dir = under(base.output_dir, subdir, "");
  std::vector<volskin::BakeOptions> options;
  for (const Job& j : jobs) {
    options.push_back(base);
    options.back().animation = j.clip;
    if (!base.output_dir.empty()) options.back().output_dir = under(base.output_dir, j.subdir, "");
    volskin::check_bake(ch, options.back());  // refused before the set-up, every clip
  }
  // Set up once (topology, corrector, base skinning), then each clip a run.
  const volskin::Baker baker(ch, base);
  if (volskin::clips_in_one_file(base.format) && jobs.size() > 1 && !base.dry_run)
    return bake_clips_rig(baker, a, jobs, goldens, base);
  int worst = 0;
  for (size_t j = 0; j < jobs.size(); ++j) {
    bake_job(baker, a, options[j], jobs[j].label);
    worst = std::max(worst, check_job(a, options[j], goldens[j], jobs[j].label));
  }
  return worst;
}

// Refused before anything is read: what cannot work whatever the inputs hold.
void check_plan(const BakeArgs& a) {
  const bool several = a.inputs.size() > 1 || a.options.animation == "all" || a.options.animation.find(',') != std::string::npos;
  if (several && (!a.options.report_path.empty() || !a.options.component_report_path.empty()))
    throw volskin::OptionError("report", "names one file, and several bakes each write their own: leave it out");
  if (several && a.options.output_dir.empty()) throw volskin::OptionError("output_dir", "an output folder is required");
  if (a.html_given && several && !a.html.empty())
    throw volskin::OptionError("html", "names one file, and several bakes each write their own: give --html alone");
  if (a.html_given && a.html.empty() && a.options.output_dir.empty())
    throw volskin::OptionError("html", "without an output folder needs a FILE");
  volskin::validate(a.check);
  if (a.check_golden.empty()) return;
  std::error_code ec;
  if (!fs::exists(a.check_golden, ec)) throw volskin::InputError(a.check_golden, "", "does not exist (--check GOLDEN)");
  if (!a.options.output_dir.empty() && fs::exists(a.options.output_dir, ec) &&
      fs::equivalent(a.check_golden, a.options.output_dir, ec))
    throw volskin::OptionError("check", "is the output folder: the bake would overwrite its own golden");
}

int run_bake(BakeArgs& a, const std::atomic<bool>& cancel) {
  if (a.task != SIZE_MAX && a.options.dry_run)
    throw volskin::OptionError("dry_run", "estimates a bake: not with --task (a task bakes its chunk)");
  if (a.task != SIZE_MAX) return run_task(a, cancel);
  if (a.skip_existing) throw volskin::OptionError("skip_existing", "goes with --task I MANIFEST");
  to_options(a);
  volskin::validate(a.options);
  check_plan(a);
  const bool several = a.inputs.size() > 1;
  std::set<std::string> used;
  int worst = 0;
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    const std::string stem = fs::path(a.inputs[i]).stem().string();
    const std::string subdir = several ? folder_name(stem, "input_" + std::to_string(i), used) : "";
    const std::string label = several ? fs::path(a.inputs[i]).filename().string() + ": " : "";
    try {
      worst = std::max(worst, bake_input(a, i, subdir, label, cancel));
    } catch (const volskin::OptionError&) {
      throw;
    } catch (const volskin::InputError& e) {
      if (!several) throw;
      std::cerr << "volskin: error: " << e.what() << "\n";
      worst = 2;
    } catch (const volskin::OutputError& e) {
      if (!several) throw;
      std::cerr << "volskin: error: " << e.what() << "\n";
      worst = 2;
    }
  }
  return worst;
}

}  // namespace

std::string flag_for_option(const std::string& option) {
  static const std::map<std::string, std::string> flags = {
      {"fps", "--fps"},
      {"output_dir", "-o"},
      {"correction.p/q", "--p/--q"},
      {"correction.smooth_iterations", "--smooth"},
      {"correction.max_change", "--max-change"},
      {"tolerance_position", "--tolerance-position"},
      {"tolerance_position_relative", "--tolerance-position-relative"},
      {"tolerance_volume", "--tolerance-volume"},
      {"frames", "--frames/--start/--end"},
      {"chunk", "--chunk"},
      {"task", "--task"},
      {"skip_existing", "--skip-existing"},
      {"format", "--format"},
      {"animation", "--animation"},
      {"report", "--report"},
      {"check", "--check"},
      {"html", "--html"},
      {"correction.mu", "--mu"},
      {"correction.normal_smoothing", "--normal-smoothing"},
      {"skinning.cor_sigma", "--cor-sigma"},
      {"skinning.cor_subdivision", "--cor-subdivision"},
      {"vat.max_width", "--vat-max-width"},
      {"axes.scale", "--scale"},
      {"max_frames", "--max-frames"},
      {"max_vertex_frames", "--max-vertex-frames"},
      {"max_output_bytes", "--max-output-size"},
      {"dry_run", "--dry-run"},
      {"max_instancing", "--max-instancing"},
      {"max_vertices", "--max-vertices"},
  };
  const auto it = flags.find(option);
  return it == flags.end() ? option : it->second;
}

Command add_bake(CLI::App& app, const std::atomic<bool>& cancel) {
  auto args = std::make_shared<BakeArgs>();
  CLI::App* bake = app.add_subcommand("bake", "Skin every sampled frame, write it and report its volume");
  add_options(bake, *args);
  bake->add_option("--task", args->task,
                   "Bake task I of the plan INPUT (a plan.jsonl from volskin plan, or its folder) into its chunk folder, "
                   "with the plan's options (here only -q and --threads apply); exit 75 when worth retrying");
  bake->add_flag("--skip-existing", args->skip_existing, "With --task: do nothing when the task's chunk is done");
  CLI::Option* html = bake->add_option("--html", args->html,
                                       "Also write the bake's HTML page (drift plot, shape measures, 3D viewer of plain "
                                       "LBS and corrected; self-contained) to FILE (default OUTPUT/report.html)")
                          ->expected(0, 1);
  return [args, &cancel, bake, html] {
    args->html_given = html->count() > 0;
    if (args->html_given && args->task != SIZE_MAX)
      throw volskin::OptionError("html", "goes with a bake, not with --task: run volskin report on the merged folder");
    for (const CLI::Option* opt : bake->get_options())  // the options as given, for the page
      if (opt->count() > 0 && !opt->get_lnames().empty() && opt->get_lnames()[0] != "help")
        args->given.emplace_back("--" + opt->get_lnames()[0], opt->as<std::string>());
    return run_bake(*args, cancel);
  };
}

}  // namespace cli
