// A farm plan: its tasks from the inputs' clips and frames, the manifest as
// JSON lines, and one task baked into its chunk folder atomically.
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <memory>

#include "bake/frame_selection.h"
#include "bake/work_limits.h"
#include "core/file_util.h"
#include "farm/farm_checks.h"
#include "formats/registry.h"
#include "formats/vat/farm_vat.h"
#include "output/bake_folder.h"
#include "volskin/baker.h"
#include "volskin/clip_list.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace volskin {

std::string FarmTask::chunk() const {
  return (fs::path(folder) / kChunksFolderName / chunk_folder_name({first, last})).string();
}

namespace {

bool farmable(const FormatDescriptor& d) { return d.farm_refusal == nullptr; }

void check_plan_options(const BakeOptions& o, size_t chunk) {
  validate(o);
  if (chunk == 0) throw OptionError("chunk", "must be at least 1 frame");
  if (!o.report_path.empty() || !o.component_report_path.empty())
    throw OptionError("report", "a plan writes each volume.csv into its bake folder: leave --report and "
                                "--report-components out");
  if (o.output_dir.empty()) throw OptionError("output_dir", "an output folder is required");
  if (const char* refusal = format_of(o.format).farm_refusal) throw OptionError("format", refusal);
}

// The frames of the clip `o` plans: its list, or the range it selects.
std::vector<size_t> planned_frames(const Character& ch, const Clip* clip, const BakeOptions& o) {
  const std::vector<double> grid = sample_times(ch, clip, o);
  std::vector<size_t> frames;
  if (o.frames.empty()) {
    const FrameRange r = select_frames(o, grid);
    for (size_t k = r.first; k <= r.last; ++k) frames.push_back(k);
    return frames;
  }
  check_frames_in_grid(ch, clip, o.frames, grid.size());
  return o.frames;
}

// The tasks of one (input, clip): its runs cut into pieces of `chunk` frames.
void add_tasks(FarmPlan& plan, const std::string& input, const std::string& animation, const std::string& folder,
               const std::vector<size_t>& frames, size_t chunk) {
  uint64_t bytes = 0;
  const std::string hash = file_fingerprint(input, bytes);
  const std::string farm = fs::path(plan.manifest).parent_path().string();
  for (const FrameRun& run : frame_runs(frames))
    for (size_t a = run.first; a <= run.last; a += chunk) {
      FarmTask t{plan.tasks.size(), input, animation, a, std::min(run.last, a + chunk - 1), folder, farm, plan.manifest,
                 bytes, hash};
      plan.tasks.push_back(t);
    }
}

}  // namespace

FarmPlan plan_farm(const std::vector<std::string>& inputs, const BakeOptions& o, size_t chunk,
                   const std::vector<std::string>& bake_args) {
  check_plan_options(o, chunk);
  const fs::path out = fs::absolute(o.output_dir).lexically_normal();
  FarmPlan plan;
  plan.manifest = (out / kManifestFileName).string();
  plan.bake_args = bake_args;
  plan.format = format_of(o.format).name;
  plan.options = o;
  plan.options.make_sink = nullptr, plan.options.on_start = nullptr, plan.options.cancel = nullptr;
  plan.has_options = true;
  std::set<std::string> used_inputs;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const Character ch = load_character(inputs[i], {o.max_vertices, o.max_instancing});
    const std::string input = fs::absolute(inputs[i]).lexically_normal().string();
    const fs::path folder = out / folder_name(fs::path(inputs[i]).stem().string(), "input_" + std::to_string(i), used_inputs);
    if (!names_several_clips(ch, o.animation) || ch.clips.empty()) {
      const std::string animation = o.animation == "all" ? "" : o.animation;
      add_tasks(plan, input, animation, folder.string(), planned_frames(ch, find_clip(ch, animation), o), chunk);
      continue;
    }
    std::set<std::string> used_clips;
    for (size_t c : listed_clips(ch, o.animation)) {
      const std::string sub = folder_name(ch.clips[c].name, "animation_" + std::to_string(c), used_clips);
      add_tasks(plan, input, clip_spec(ch, c), (folder / sub).string(), planned_frames(ch, &ch.clips[c], o), chunk);
    }
  }
  return plan;
}

namespace {

// A plan's folder: refused when it holds a plan, unless `force`, which
// removes the earlier plan's chunks and merged bakes from the folders planned.
void prepare_plan_folder(const FarmPlan& plan, bool force) {
  std::error_code ec;
  if (!fs::exists(plan.manifest, ec)) return;
  if (!force)
    throw OutputError(plan.manifest + ": a plan is there already (--force replaces it, its chunks and merged bakes)");
  for (const FarmTask& t : plan.tasks) {
    if (!fs::is_directory(t.folder, ec)) continue;
    const std::unique_ptr<OutputDirLock> lock = prepare_output_dir(t.folder, true);
    fs::remove_all(fs::path(t.folder) / kChunksFolderName, ec);
    fs::remove(fs::path(t.folder) / kReportFileName, ec);
    fs::remove(fs::path(t.folder) / kVatErrorsFileName, ec);  // an unfinished vat merge's
  }
}

}  // namespace

void write_manifest(const FarmPlan& plan, bool force) {
  prepare_plan_folder(plan, force);
  const fs::path dir = fs::path(plan.manifest).parent_path();
  json header{
      {"volskin_plan", 1}, {"tasks", plan.tasks.size()}, {"format", plan.format}, {"bake_args", plan.bake_args}};
  if (plan.has_options) header["options"] = json::parse(options_to_json(plan.options));
  std::string text = header.dump() + "\n";
  for (const FarmTask& t : plan.tasks)
    text += json{{"task", t.index}, {"input", t.input}, {"input_bytes", t.input_bytes}, {"input_hash", t.input_hash},
                 {"animation", t.animation}, {"first", t.first}, {"last", t.last},
                 {"folder", fs::path(t.folder).lexically_relative(dir).string()}}.dump() + "\n";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the plan's folder: " + ec.message());
  write_file_atomic(plan.manifest, text);
}

namespace {

// One line of a manifest, its fields checked by name and type.
struct ManifestLine {
  const std::string& path;
  size_t number;
  json j;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path, "line " + std::to_string(number), what);
  }
  const json& field(const char* name, json::value_t type) const {
    const auto it = j.find(name);
    const bool number_ok = type == json::value_t::number_unsigned && it != j.end() && it->is_number_unsigned();
    if (it == j.end() || (it->type() != type && !number_ok))
      fail(std::string("'") + name + "' is missing or not " +
           (type == json::value_t::string ? "a string" : type == json::value_t::array ? "an array" : "a whole number"));
    return *it;
  }
  size_t count(const char* name) const { return field(name, json::value_t::number_unsigned).get<size_t>(); }
  std::string text(const char* name) const { return field(name, json::value_t::string).get<std::string>(); }
};

FarmTask read_task(const ManifestLine& l, const fs::path& dir, size_t index) {
  FarmTask t;
  t.index = l.count("task");
  if (t.index != index) l.fail("task " + std::to_string(t.index) + " where task " + std::to_string(index) + " belongs");
  t.input = l.text("input");
  if (t.input.find('\0') != std::string::npos || t.input.size() > 4096) l.fail("'input' is not a file name");
  t.input_bytes = l.count("input_bytes");
  t.input_hash = l.text("input_hash");
  t.animation = l.text("animation");
  t.first = l.count("first");
  t.last = l.count("last");
  if (t.first > t.last) l.fail("'first' is after 'last'");
  if (t.last >= 1000000000) l.fail("'last' is past frame 1e9, beyond any clip volskin bakes");
  const std::string folder = l.text("folder");
  if (const std::string problem = farm_folder_problem(dir, folder); !problem.empty()) l.fail(problem);
  t.folder = (dir / folder).lexically_normal().string();
  t.farm = dir.string();
  t.manifest = l.path;
  return t;
}

}  // namespace

FarmPlan read_manifest(const std::string& given) {
  std::error_code ec;
  const std::string path = fs::is_directory(given, ec) ? (fs::path(given) / kManifestFileName).string() : given;
  const std::string text = read_file(path);
  const fs::path dir = fs::absolute(path).lexically_normal().parent_path();
  FarmPlan plan;
  plan.manifest = path;
  size_t number = 0, declared = 0, from = 0;
  while (from < text.size()) {
    size_t to = text.find('\n', from);
    if (to == std::string::npos) to = text.size();
    ManifestLine l{path, ++number, json::parse(text.substr(from, to - from), nullptr, false)};
    from = to + 1;
    if (l.j.is_discarded() || !l.j.is_object()) l.fail("not a JSON object (a plan.jsonl line)");
    if (number > 1) {
      if (plan.tasks.size() == declared) l.fail("more tasks than the " + std::to_string(declared) + " the header declares");
      plan.tasks.push_back(read_task(l, dir, plan.tasks.size()));
      continue;
    }
    if (!l.j.contains("volskin_plan") || l.j["volskin_plan"] != 1) l.fail("not a volskin plan (no \"volskin_plan\":1)");
    declared = l.count("tasks");
    plan.format = l.text("format");
    const FormatDescriptor* format = find_format(plan.format);
    if (!format || !farmable(*format)) l.fail("'format' is " + plan.format + ", not " + format_names(farmable, "or"));
    for (const json& a : l.field("bake_args", json::value_t::array)) {
      if (!a.is_string()) l.fail("'bake_args' holds a value that is not a string");
      plan.bake_args.push_back(a.get<std::string>());
    }
    if (l.j.contains("options")) {
      try {
        plan.options = options_from_json(l.field("options", json::value_t::object).dump(), path);
      } catch (const InputError& e) {
        l.fail("options." + e.field() + " " + e.problem());
      }
      plan.has_options = true;
    }
  }
  if (number == 0) throw InputError(path, "", "empty file: not a volskin plan");
  if (plan.tasks.size() != declared)
    throw InputError(path, "line " + std::to_string(number), "the header declares " + std::to_string(declared) +
                                                               " tasks, the file holds " + std::to_string(plan.tasks.size()));
  return plan;
}

bool task_done(const FarmTask& t) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(t.chunk()) / kReportFileName, ec);
}

namespace {

// The task's frames in its clip, its input the file planned, its folders under the plan's.
void check_task(const Character& ch, const BakeOptions& o, const FarmTask& t) {
  check_task_input(t);
  check_task_paths(t);
  const Clip* clip = find_clip(ch, t.animation);
  try {
    check_frames_in_grid(ch, clip, {t.last}, sample_times(ch, clip, o).size());
  } catch (const OptionError& e) {
    throw InputError(t.manifest, "line " + std::to_string(t.index + 2), e.problem());
  }
}

}  // namespace

namespace {

// The task's bake options: its frames, its clip, its part sink where the
// format assembles parts.
BakeOptions task_bake_options(const BakeOptions& options, const FarmTask& t) {
  BakeOptions o = options;
  o.frames.clear();
  o.first_frame = t.first, o.last_frame = t.last, o.start_time = o.end_time = NAN;
  o.animation = t.animation;
  o.force = false;
  const FormatDescriptor& format = format_of(o.format);
  if (format.make_part_sink) {  // the parts the merge assembles (the rig, the textures from every frame)
    o.make_sink = format.make_part_sink;
    // A whole-clip format takes no frame selection; the task's sink bakes one.
    if (format.frames == FrameRule::WholeClip) o.format = OutputFormat::None;
  }
  return o;
}

// The checked task baked into a temporary folder, renamed into its chunk.
BakeSummary bake_checked_task(const Baker& baker, BakeOptions o, const FarmTask& t, const ProgressFn& progress) {
  const fs::path chunk = t.chunk(), parent = chunk.parent_path();
  const std::string suffix = chunk.filename().string() + "-" + std::to_string(::getpid());
  const fs::path tmp = parent / (".tmp-" + suffix), old = parent / (".old-" + suffix);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw OutputError(parent.string() + ": cannot create the chunks' folder: " + ec.message());
  fs::remove_all(tmp, ec);
  o.output_dir = tmp.string();
  BakeSummary s;
  try {
    s = baker.run(o, o, progress);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // An earlier chunk (a retry) is moved aside first: rename() cannot replace a folder that is not empty.
  const bool earlier = fs::exists(chunk, ec);
  if (earlier) fs::rename(chunk, old, ec);
  if (!ec) fs::rename(tmp, chunk, ec);
  if (ec) {
    const std::string why = ec.message();
    if (earlier && !fs::exists(chunk, ec)) fs::rename(old, chunk, ec);  // the earlier chunk back
    fs::remove_all(tmp, ec);
    throw OutputError(chunk.string() + ": cannot rename the finished chunk into place: " + why);
  }
  fs::remove_all(old, ec);
  s.output = chunk.string();
  s.report_path = (chunk / kReportFileName).string();
  return s;
}

}  // namespace

BakeSummary bake_task(const Baker& baker, const BakeOptions& options, const FarmTask& t, const ProgressFn& progress) {
  const BakeOptions o = task_bake_options(options, t);
  check_task(baker.character(), o, t);
  return bake_checked_task(baker, o, t, progress);
}

BakeSummary bake_task(const Character& ch, const BakeOptions& options, const FarmTask& t, const ProgressFn& progress) {
  const BakeOptions o = task_bake_options(options, t);
  check_task(ch, o, t);
  check_bake(ch, o);  // refused before the set-up
  const Baker baker(ch, o);
  return bake_checked_task(baker, o, t, progress);
}

}  // namespace volskin
