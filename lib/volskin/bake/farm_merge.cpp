// The merge of a bake folder's chunks: every frame in exactly one chunk, the
// report rows joined in frame order, the frame files moved up.
#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "bake/farm_rig.h"
#include "bake/farm_vat.h"
#include "bake/frame_selection.h"
#include "core/file_util.h"
#include "core/frame_list.h"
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

Chunk read_chunk(const fs::path& dir) {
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
  c.files = list_frame_files(dir.string(), {".obj", ".glb", ".rigdelta", ".vatframe"});
  for (const auto& [k, path] : c.files)
    if (std::none_of(c.rows.begin(), c.rows.end(), [k = k](const FrameRow& r) { return r.frame == k; }))
      throw InputError(path, "", "frame " + std::to_string(k) + " has no row in the chunk's volume.csv");
  if (!c.files.empty() && c.files.size() != c.rows.size())
    throw InputError(dir.string(), "", std::to_string(c.files.size()) + " frame files for " +
                                           std::to_string(c.rows.size()) + " rows: an incomplete chunk");
  return c;
}

// The chunks under folder/chunks, by name; temporaries (".tmp-...") left out.
std::vector<Chunk> read_chunks(const fs::path& chunks) {
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(chunks, ec))
    if (std::error_code is; e.is_directory(is) && e.path().filename().string()[0] != '.') dirs.push_back(e.path());
  if (ec) throw InputError(chunks.string(), "", "cannot read folder: " + ec.message());
  std::sort(dirs.begin(), dirs.end());
  std::vector<Chunk> parts;
  for (const fs::path& d : dirs) parts.push_back(read_chunk(d));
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
  fs::rename(from, to, ec);
  if (ec) throw OutputError(to.string() + ": cannot move " + from.string() + " here: " + ec.message());
}

}  // namespace

void merge_chunks(const std::string& folder, const std::vector<size_t>& expected) {
  const fs::path chunks = fs::path(folder) / kChunksFolderName;
  std::error_code ec;
  const std::vector<Chunk> parts = fs::is_directory(chunks, ec) ? read_chunks(chunks) : std::vector<Chunk>{};
  const auto where = locate(folder, parts, expected);
  std::vector<FrameRow> rows;
  for (const auto& [k, at] : where) rows.push_back(parts[at.first].rows[at.second]);
  keep_whole_bake_checks(rows);
  const std::vector<std::string> names = split(parts[0].header, ',');
  const size_t method = size_t(std::find(names.begin(), names.end(), "exact_method") - names.begin());
  std::string text = parts[0].header + "\n";
  size_t i = 0;
  for (const auto& [k, at] : where) text += with_method(parts[at.first].lines[at.second], method, rows[i++]) + "\n";
  // Frame files and the OBJ materials (the same in every chunk) moved up;
  // the report last: a folder with its volume.csv is merged.
  for (const Chunk& c : parts)
    for (const auto& [k, path] : c.files) move_file(path, fs::path(folder) / fs::path(path).filename());
  for (const auto& e : fs::directory_iterator(parts[0].dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kReportFileName && name != kLockFileName && !fs::exists(fs::path(folder) / name, ec))
      move_file(e.path(), fs::path(folder) / name);
  }
  write_file_atomic((fs::path(folder) / kReportFileName).string(), text);
  fs::remove_all(chunks, ec);
  if (ec) throw OutputError(chunks.string() + ": cannot remove the merged chunks: " + ec.message());
}

namespace {

// A rig folder's rig, from the deltas its tasks wrote, or a vat folder's
// textures, from their frames (the frames one range).
void finish_folder(const FarmPlan& plan, const FarmTask& t, const std::vector<size_t>& frames,
                   const TaskOptionsFn& options) {
  if (!options) throw InternalError("merge_farm: a " + plan.format + " plan needs the tasks' options");
  if (frame_runs(frames).size() != 1)
    throw InputError(plan.manifest, "", t.folder + ": a " + plan.format + "'s frames must be one range, the plan lists " +
                                            frame_list(frames));
  BakeOptions o = options(plan, t);
  o.animation = t.animation;
  if (plan.format == "rig") assemble_rig(t.folder, load_character(t.input), o, frames.front(), frames.back());
  else assemble_vat(t.folder, load_character(t.input), o);
}

}  // namespace

std::vector<std::string> merge_farm(const std::string& path, const TaskOptionsFn& options) {
  const FarmPlan plan = read_manifest(path);
  std::vector<const FarmTask*> folders;  // the first task of each folder
  std::map<std::string, std::vector<size_t>> expected;
  for (const FarmTask& t : plan.tasks) {
    if (!expected.count(t.folder)) folders.push_back(&t);
    for (size_t k = t.first; k <= t.last; ++k) expected[t.folder].push_back(k);
  }
  std::vector<std::string> merged;
  for (const FarmTask* t : folders) {
    const std::string& folder = t->folder;
    std::vector<size_t>& frames = expected[folder];
    std::sort(frames.begin(), frames.end());
    std::error_code ec;
    const bool has_chunks = fs::is_directory(fs::path(folder) / kChunksFolderName, ec);
    const bool rig = plan.format == "rig", vat = plan.format == "vat";
    const bool unfinished = (rig && has_rig_deltas(folder)) || (vat && has_vat_frames(folder));
    if (!has_chunks && fs::exists(fs::path(folder) / kReportFileName, ec) && !unfinished) continue;  // merged before
    if (!fs::is_directory(folder, ec)) merge_chunks(folder, frames);  // names the missing frames
    const OutputDirLock lock(folder);
    if (vat && has_chunks) gather_vat_errors(folder);
    if (has_chunks || !(rig || vat)) merge_chunks(folder, frames);
    if (rig || vat) finish_folder(plan, *t, frames, options);
    merged.push_back(folder);
  }
  return merged;
}

}  // namespace volskin
