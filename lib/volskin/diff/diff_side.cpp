#include "diff/diff_side.h"

#include <algorithm>
#include <filesystem>

#include "core/frame_list.h"
#include "core/strings.h"
#include "formats/registry.h"
#include "formats/rig/rig_frames.h"
#include "formats/rig/rig_marker.h"
#include "gltf/document.h"
#include "gltf/reader.h"
#include "output/bake_folder.h"
#include "output/frame_reader.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

std::map<size_t, FrameRow> index_rows(const std::vector<FrameRow>& rows) {
  std::map<size_t, FrameRow> by_frame;
  for (const FrameRow& r : rows) by_frame[r.frame] = r;
  return by_frame;
}

void read_side_report(const std::string& csv, Side& side) {
  require_regular_file(csv);
  side.report = index_rows(read_report(csv));
  side.has_report = true;
  if (side.report.empty()) throw InputError(csv, "", "has a header but no rows: not a finished bake's report");
}

// The report and the frames of one folder describe the same frames; where
// they do not, the folder is incomplete (a frame file removed, a row edited).
void check_rows_match_frames(const std::string& dir, Side& side) {
  if (!side.geometry || !side.has_report) return;
  const std::vector<size_t> ks = side.geometry->frames();
  std::vector<size_t> no_row, no_frame;
  for (size_t k : ks)
    if (!side.report.count(k)) no_row.push_back(k);
  for (const auto& [k, r] : side.report)
    if (!std::binary_search(ks.begin(), ks.end(), k)) no_frame.push_back(k);
  const std::string csv = (fs::path(dir) / kReportFileName).string();
  if (!no_row.empty())
    side.problems.push_back(csv + " has no row for " + frame_list(no_row) + " of the folder's " + side.geometry->describe());
  if (!no_frame.empty())
    side.problems.push_back(csv + " has rows for " + frame_list(no_frame) + " that the folder's " +
                            side.geometry->describe() + " lack");
}

// A clip folder of a rig of several clips (--format rig --animation all)
// holds its report; the rig, one folder up, records the folder's name.
std::unique_ptr<FrameSource> clips_rig_of(const std::string& path, const Side& side) {
  const fs::path dir = fs::path(path).lexically_normal();
  const std::string name = (dir.has_filename() ? dir : dir.parent_path()).filename().string();
  const fs::path parent = (dir.has_filename() ? dir : dir.parent_path()).parent_path();
  std::error_code ec;
  if (name.empty() || !fs::is_directory(parent.empty() ? "." : parent, ec)) return nullptr;
  const std::vector<std::string> rigs = rig_files(parent.empty() ? "." : parent.string());
  if (rigs.size() != 1) return nullptr;
  RigMarker marker;
  if (!read_rig_marker(*read_gltf_document(rigs[0]), marker)) return nullptr;
  for (const RigMarkerClip& c : marker.clips)
    if (c.folder == name) return open_gltf_frames(rigs[0], side, name);
  return nullptr;
}

Side open_folder(const std::string& path) {
  Side side;
  side.path = path;
  const fs::path csv = fs::path(path) / kReportFileName;
  std::error_code ec;
  if (fs::exists(fs::symlink_status(csv, ec))) read_side_report(csv.string(), side);
  // Each format's reader, in the registry's order of trying (formats sharing one, once).
  std::vector<const FormatDescriptor*> order;
  for (const FormatDescriptor* d : formats())
    if (d->open_folder) order.push_back(d);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->open_order < b->open_order; });
  for (size_t i = 0; i < order.size() && !side.geometry; ++i)
    if (i == 0 || order[i]->open_folder != order[i - 1]->open_folder) side.geometry = order[i]->open_folder(path, side);
  if (!side.geometry && side.has_report) side.geometry = clips_rig_of(path, side);
  if (!side.geometry && !side.has_report)
    throw InputError(path, "", "no frame_NNNN.obj/.glb files, rig .glb, vat.json, point cache or volume.csv: not a volskin bake folder");
  check_rows_match_frames(path, side);
  return side;
}

}  // namespace

Side open_side(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return open_folder(path);
  require_regular_file(path);
  Side side;
  side.path = path;
  if (ends_with(path, ".csv")) {
    read_side_report(path, side);
    return side;
  }
  const FormatDescriptor* d = frame_file_format(path);  // a frame file, or a rig (.glb)
  if (!d || !d->open_file)
    throw InputError(path, "", "not a bake folder, report (.csv), frame (.obj, .glb) or rig (.glb, .gltf)");
  side.geometry = d->open_file(path, side);
  return side;
}

}  // namespace volskin
