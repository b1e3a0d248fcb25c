// The merge of a bake folder's chunks: every frame in exactly one chunk, the
// report rows joined in frame order, the frame files moved up.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "bake/frame_selection.h"
#include "core/file_util.h"
#include "core/frame_list.h"
#include "farm/chunk_frames.h"
#include "formats/registry.h"
#include "formats/rig/farm_rig.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/gltf.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

// One chunk's report: its header, its row lines as written, and their values.
struct Chunk {
  fs::path dir;
  std::string csv;
  std::string header;
  std::vector<std::string> lines;
  std::vector<FrameRow> rows;
  std::map<size_t, std::string> files;  // frame files by index
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  size_t from = 0;
  for (size_t i = 0; i <= text.size(); ++i)
    if (i == text.size() || text[i] == sep) {
      parts.push_back(text.substr(from, i - from));
      from = i + 1;
    }
  return parts;
}

// Written before a merge moves its first frame, removed once the chunks are:
// a merge cut short (a signal, a crash) is finished by the next.
constexpr const char* kMergeMarkerName = ".volskin-merging";

// `moved`: the folder's frame files when a merge was cut short (its frames
// there count as the chunk's), else empty.
Chunk read_chunk(const fs::path& dir, const std::map<size_t, std::string>& moved) {
  Chunk c{dir, (dir / kReportFileName).string()};
  uint64_t size = 0;
  if (const std::string problem = input_file_problem(c.csv, size); !problem.empty())
    throw InputError(c.csv, "", problem + " (a chunk folder holds its volume.csv once its task finished)");
  c.rows = read_report(c.csv);
  std::vector<std::string> lines = split(read_file(c.csv), '\n');
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  c.header = lines.front();
  c.lines.assign(lines.begin() + 1, lines.end());
  if (c.lines.size() != c.rows.size()) throw InputError(c.csv, "", "blank lines among the rows: not a chunk's report");
  c.files = list_frame_files(dir.string(), frame_file_extensions(true));
  for (const FrameRow& r : c.rows)
    if (const auto it = moved.find(r.frame); it != moved.end() && !c.files.count(r.frame)) c.files.insert(*it);
  for (const auto& [k, path] : c.files)
    if (std::none_of(c.rows.begin(), c.rows.end(), [k = k](const FrameRow& r) { return r.frame == k; }))
      throw InputError(path, "", "frame " + std::to_string(k) + " has no row in the chunk's volume.csv");
  if (!c.files.empty() && c.files.size() != c.rows.size())
    throw InputError(dir.string(), "", std::to_string(c.files.size()) + " frame files for " +
                                           std::to_string(c.rows.size()) + " rows: an incomplete chunk");
  return c;
}

// The chunks under folder/chunks, by name; temporaries (".tmp-...") left out.
std::vector<Chunk> read_chunks(const fs::path& chunks, const std::map<size_t, std::string>& moved) {
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(chunks, ec)) {
    if (e.path().filename().string()[0] == '.') continue;
    if (std::error_code is; e.is_symlink(is))
      throw InputError(e.path().string(), "", "is a symbolic link: a chunk is a folder its task wrote");
    if (std::error_code is; e.is_directory(is)) dirs.push_back(e.path());
  }
  if (ec) throw InputError(chunks.string(), "", "cannot read folder: " + ec.message());
  std::sort(dirs.begin(), dirs.end());
  std::vector<Chunk> parts;
  for (const fs::path& d : dirs) parts.push_back(read_chunk(d, moved));
  return parts;
}

// Where each frame is: (chunk, row); a frame in two chunks, a frame of no
// chunk that `expected` lists, or one that it does not are refused.
std::map<size_t, std::pair<size_t, size_t>> locate(const std::string& folder, const std::vector<Chunk>& parts,
                                                   const std::vector<size_t>& expected) {
  std::map<size_t, std::pair<size_t, size_t>> where;
  for (size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].header != parts[0].header)
      throw InputError(parts[p].csv, "line 1", "its columns are not those of " + parts[0].csv + ": chunks of two bakes");
    for (size_t i = 0; i < parts[p].rows.size(); ++i) {
      const size_t k = parts[p].rows[i].frame;
      const auto [at, fresh] = where.emplace(k, std::make_pair(p, i));
      if (!fresh)
        throw InputError(parts[p].csv, "frame " + std::to_string(k),
                         "duplicated: frame " + std::to_string(k) + " is also in " + parts[at->second.first].csv);
      if (!std::binary_search(expected.begin(), expected.end(), k))
        throw InputError(parts[p].csv, "frame " + std::to_string(k), "frame " + std::to_string(k) + " is not in the plan");
    }
  }
  std::vector<size_t> missing;
  for (size_t k : expected)
    if (!where.count(k)) missing.push_back(k);
  if (!missing.empty())
    throw InputError(folder, "", frame_list(missing) + " missing: no chunk under " + kChunksFolderName +
                                     "/ holds them (run their tasks again, then merge)");
  return where;
}

// The row's exact_method field set to that of `r` (column `column`).
std::string with_method(const std::string& line, size_t column, const FrameRow& r) {
  std::vector<std::string> f = split(line, ',');
  if (column < f.size() && (f[column] == "fast" || f[column] == "fast+cgal"))
    f[column] = r.exact_method == ExactMethod::FastCgal ? "fast+cgal" : "fast";
  std::string out;
  for (size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

void move_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (from == to) return;  // moved by a merge cut short
  fs::rename(from, to, ec);
  if (ec) throw OutputError(to.string() + ": cannot move " + from.string() + " here: " + ec.message());
}

}  // namespace

namespace {

// The chunks of `folder`, and the frames a merge cut short moved already; a
// frame file in the folder that no such merge moved is refused.
std::vector<Chunk> read_folder_chunks(const fs::path& folder, bool resuming) {
  std::error_code ec;
  const std::map<size_t, std::string> there = list_frame_files(folder.string(), frame_file_extensions(true));
  if (!resuming && !there.empty())
    throw InputError(there.begin()->second, "", "is in the bake folder before its merge: no chunk wrote it (remove it)");
  const fs::path chunks = folder / kChunksFolderName;
  return fs::is_directory(chunks, ec) ? read_chunks(chunks, there) : std::vector<Chunk>{};
}

// The merged report: the chunks' rows in frame order.
std::string merged_report(const std::vector<Chunk>& parts, const std::map<size_t, std::pair<size_t, size_t>>& where) {
  std::vector<FrameRow> rows;
  for (const auto& [k, at] : where) rows.push_back(parts[at.first].rows[at.second]);
  keep_whole_bake_checks(rows);
  const std::vector<std::string> names = split(parts[0].header, ',');
  const size_t method = size_t(std::find(names.begin(), names.end(), "exact_method") - names.begin());
  std::string text = parts[0].header + "\n";
  size_t i = 0;
  for (const auto& [k, at] : where) text += with_method(parts[at.first].lines[at.second], method, rows[i++]) + "\n";
  return text;
}

}  // namespace

void merge_chunks(const std::string& folder, const std::vector<size_t>& expected) {
  const fs::path chunks = fs::path(folder) / kChunksFolderName, marker = fs::path(folder) / kMergeMarkerName;
  std::error_code ec;
  const std::vector<Chunk> parts = read_folder_chunks(folder, fs::exists(marker, ec));
  const auto where = locate(folder, parts, expected);
  std::map<size_t, std::string> frames;  // every frame file, checked before any is moved
  for (const Chunk& c : parts) frames.insert(c.files.begin(), c.files.end());
  check_chunk_frames(frames);
  const std::string text = merged_report(parts, where);
  write_file_atomic(marker.string(), "a volskin merge moves the frames of chunks/ here\n");
  // Frame files and the OBJ materials (the same in every chunk) moved up;
  // the report last: a folder with its volume.csv is merged.
  for (const auto& [k, path] : frames) move_file(path, fs::path(folder) / fs::path(path).filename());
  for (const auto& e : fs::directory_iterator(parts[0].dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kReportFileName && name != kLockFileName && name != kBakeRecordFileName &&
        !fs::exists(fs::path(folder) / name, ec))
      move_file(e.path(), fs::path(folder) / name);
  }
  write_file_atomic((fs::path(folder) / kReportFileName).string(), text);
  fs::remove_all(chunks, ec);
  if (ec) throw OutputError(chunks.string() + ": cannot remove the merged chunks: " + ec.message());
  fs::remove(marker, ec);
}

namespace {

// A folder's files assembled from the parts its tasks wrote (a rig from
// the deltas, a vat's textures from their frames; the frames one range).
void finish_folder(const FarmPlan& plan, const FormatDescriptor& format, const FarmTask& t,
                   const std::vector<size_t>& frames, const TaskOptionsFn& options) {
  if (!options) throw InternalError("merge_farm: a " + plan.format + " plan needs the tasks' options");
  if (frame_runs(frames).size() != 1)
    throw InputError(plan.manifest, "", t.folder + ": a " + plan.format + "'s frames must be one range, the plan lists " +
                                            frame_list(frames));
  BakeOptions o = options(plan, t);
  o.animation = t.animation;
  const Character ch = load_character(t.input, {o.max_vertices, o.max_instancing});
  format.assemble(t.folder, ch, o, frames.front(), frames.back());
}

// The rig of an input's several clips, from the deltas in their folders
// (each merged above); nothing when no folder holds deltas any more (the rig
// was written by an earlier merge).
void finish_clips_rig(const FarmPlan& plan, const FormatDescriptor& format, const std::vector<const FarmTask*>& tasks,
                      const std::map<std::string, std::vector<size_t>>& expected, const TaskOptionsFn& options) {
  if (!options) throw InternalError("merge_farm: a " + plan.format + " plan needs the tasks' options");
  if (std::none_of(tasks.begin(), tasks.end(), [&](const FarmTask* t) { return format.has_parts(t->folder); })) return;
  std::vector<RigClipFolder> clips;
  for (const FarmTask* t : tasks) {
    const std::vector<size_t>& frames = expected.at(t->folder);
    if (frame_runs(frames).size() != 1)
      throw InputError(plan.manifest, "", t->folder + ": a " + plan.format + "'s frames must be one range, the plan lists " +
                                              frame_list(frames));
    BakeOptions o = options(plan, *t);
    o.animation = t->animation;
    clips.push_back({t->folder, o, frames.front(), frames.back()});
  }
  const BakeOptions& o = clips.front().options;
  const Character ch = load_character(tasks.front()->input, {o.max_vertices, o.max_instancing});
  format.assemble_clips(clips, ch);
}

}  // namespace

namespace {

// Every task's paths, input and frames checked before a frame is counted.
void check_plan_tasks(const FarmPlan& plan, const TaskOptionsFn& options) {
  std::set<std::string> inputs;
  BakeOptions o;
  for (const FarmTask& t : plan.tasks) {
    check_task_paths(t);
    if (inputs.insert(t.input).second) check_task_input(t);
    if (options && (&t == &plan.tasks.front() || t.input != (&t - 1)->input)) o = options(plan, t);
    if (options) check_task_options(plan, t, o);
    else if (t.last >= o.max_frames)
      throw InputError(plan.manifest, "line " + std::to_string(t.index + 2), "'last' is past --max-frames");
  }
}

}  // namespace

std::vector<std::string> merge_farm(const std::string& path, const TaskOptionsFn& given) {
  const FarmPlan plan = read_manifest(path);
  // Without the front end's options, those the plan stores.
  const TaskOptionsFn options =
      given || !plan.has_options ? given : [](const FarmPlan& p, const FarmTask&) { return p.options; };
  check_plan_tasks(plan, options);
  std::vector<const FarmTask*> folders;  // the first task of each folder
  std::map<std::string, std::vector<size_t>> expected;
  for (const FarmTask& t : plan.tasks) {
    if (!expected.count(t.folder)) folders.push_back(&t);
    for (size_t k = t.first; k <= t.last; ++k) expected[t.folder].push_back(k);
  }
  const FormatDescriptor* format = find_format(plan.format);
  if (!format) throw InternalError("merge_farm: no format " + plan.format);  // read_manifest refused it
  // A rig plan's input with several clip folders gets one rig of them all, once they are merged.
  std::map<std::string, std::vector<const FarmTask*>> clips_of;
  if (format->assemble_clips)
    for (const FarmTask* t : folders) clips_of[t->input].push_back(t);
  std::vector<std::string> merged;
  for (const FarmTask* t : folders) {
    const std::string& folder = t->folder;
    std::vector<size_t>& frames = expected[folder];
    std::sort(frames.begin(), frames.end());
    std::error_code ec;
    const bool has_chunks = fs::is_directory(fs::path(folder) / kChunksFolderName, ec);
    const bool parts = format->assemble != nullptr;  // the tasks wrote parts, which the merge assembles
    const bool unfinished = format->has_parts && format->has_parts(folder);
    if (!has_chunks && fs::exists(fs::path(folder) / kReportFileName, ec) && !unfinished) {  // merged before
      fs::remove(fs::path(folder) / kMergeMarkerName, ec);  // that of a merge cut short at its very end
      continue;
    }
    if (!fs::is_directory(folder, ec)) merge_chunks(folder, frames);  // names the missing frames
    OutputDirLock lock(folder);
    lock.track();  // what the merge moves in and writes is volskin's
    remove_temporaries(folder);  // a merge cut short left them
    if (format->gather_parts && has_chunks) format->gather_parts(folder);
    if (has_chunks || !parts) merge_chunks(folder, frames);
    if (parts && !(format->assemble_clips && clips_of[t->input].size() > 1))
      finish_folder(plan, *format, *t, frames, options);
    merged.push_back(folder);
  }
  for (const auto& [input, tasks] : clips_of)
    if (tasks.size() > 1) finish_clips_rig(plan, *format, tasks, expected, options);
  return merged;
}

}  // namespace volskin
