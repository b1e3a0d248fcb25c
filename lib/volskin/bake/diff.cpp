#include "volskin/diff.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "core/file_util.h"
#include "core/float_format.h"
#include "core/strings.h"
#include "output/bake_folder.h"
#include "output/frame_reader.h"
#include "output/vat_reader.h"
#include "volskin/errors.h"
#include "volskin/report.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

// What one side of a diff holds: frame files by index and/or a report.
struct Side {
  std::map<size_t, std::string> frames;
  std::map<size_t, FrameRow> report;  // by frame index
  bool has_report = false;
  std::shared_ptr<const VatBake> vat;  // a VAT folder: frames come from its texture (`frames` lists the folder)
  ObjMesh frame(size_t k) const { return vat ? read_vat_frame(*vat, k) : read_frame(frames.at(k)); }
};

std::map<size_t, FrameRow> index_rows(const std::vector<FrameRow>& rows) {
  std::map<size_t, FrameRow> by_frame;
  for (const FrameRow& r : rows) by_frame[r.frame] = r;
  return by_frame;
}

Side open_side(const std::string& path) {
  Side side;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    side.frames = list_frame_files(path, {".obj", ".glb"});
    if (is_vat_folder(path)) {
      if (!side.frames.empty()) throw InputError(path, "", "holds both vat.json and frame files: two bakes in one folder");
      side.vat = std::make_shared<VatBake>(open_vat_bake(path));
      for (size_t k = 0; k < side.vat->layout.frames; ++k) side.frames[k] = path;
    }
    const fs::path csv = fs::path(path) / kReportFileName;
    if (fs::exists(csv, ec)) {
      side.report = index_rows(read_report(csv.string()));
      side.has_report = true;
    }
    if (side.frames.empty() && !side.has_report)
      throw InputError(path, "", "no frame_NNNN.obj/.glb files and no volume.csv: not a volskin bake folder");
    return side;
  }
  if (!fs::exists(path, ec)) throw InputError(path, "", "does not exist");
  if (ends_with(path, ".csv")) {
    side.report = index_rows(read_report(path));
    side.has_report = true;
  } else {
    side.frames[0] = path;
  }
  return side;
}

const FrameRow* row_for(const Side& s, size_t k) {
  const auto it = s.report.find(k);
  return it == s.report.end() ? nullptr : &it->second;
}

// The volume a report row stands for: the exact one when it was computed.
double row_volume(const FrameRow& r) { return std::isnan(r.exact_volume) ? r.corrected_volume : r.exact_volume; }
double row_drift(const FrameRow& r) { return std::isnan(r.exact_drift) ? r.corrected_drift : r.exact_drift; }

// Max and RMS vertex distance of two frames with the same vertices and
// triangles; otherwise d.problem says what differs.
void compare_geometry(const ObjMesh& ma, const ObjMesh& mb, FrameDiff& d) {
  if (ma.positions.size() != mb.positions.size()) {
    d.problem = "vertex count differs: " + std::to_string(ma.positions.size() / 3) + " vs " +
                std::to_string(mb.positions.size() / 3);
    return;
  }
  if (ma.triangles != mb.triangles) {
    d.problem = "topology differs (" + std::to_string(ma.triangles.size() / 3) + " vs " +
                std::to_string(mb.triangles.size() / 3) + " triangles)";
    return;
  }
  double mx = 0, sq = 0;
  for (size_t i = 0; i < ma.positions.size(); i += 3) {
    const double dx = mb.positions[i] - ma.positions[i], dy = mb.positions[i + 1] - ma.positions[i + 1],
                 dz = mb.positions[i + 2] - ma.positions[i + 2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    mx = std::max(mx, d2);
    sq += d2;
  }
  d.max_distance = std::sqrt(mx);
  d.rms_distance = ma.positions.empty() ? 0 : std::sqrt(sq / double(ma.positions.size() / 3));
}

struct Comparison {
  const Side& a;
  const Side& b;
  const std::string& a_path;
  const std::string& b_path;
  bool geometry, reports;
  DiffResult& result;

  void differ(const std::string& what) {
    result.differences.push_back(what);
    result.within_tolerance = false;
  }

  // The frame indices both sides have; the others are differences.
  std::vector<size_t> pair_frames() {
    std::vector<size_t> indices;
    if (geometry) {
      if (a.frames.size() != b.frames.size())
        differ("frame count differs: " + std::to_string(a.frames.size()) + " vs " + std::to_string(b.frames.size()));
      for (const auto& [k, path] : a.frames)
        if (b.frames.count(k)) indices.push_back(k);
        else differ("frame " + std::to_string(k) + " only in " + a_path);
      for (const auto& [k, path] : b.frames)
        if (!a.frames.count(k)) differ("frame " + std::to_string(k) + " only in " + b_path);
    } else {
      if (a.report.size() != b.report.size())
        differ("frame count differs: " + std::to_string(a.report.size()) + " vs " + std::to_string(b.report.size()));
      for (const auto& [k, r] : a.report)
        if (row_for(b, k)) indices.push_back(k);
    }
    return indices;
  }

  FrameDiff compare(size_t k) {
    FrameDiff d;
    d.frame = k;
    if (geometry) {
      const ObjMesh ma = a.frame(k), mb = b.frame(k);
      compare_geometry(ma, mb, d);
      if (d.problem.empty() && !reports) {
        d.volume_a = frame_volume(ma);
        d.volume_b = frame_volume(mb);
      }
    }
    const FrameRow* ra = reports ? row_for(a, k) : nullptr;
    const FrameRow* rb = reports ? row_for(b, k) : nullptr;
    if (ra && rb) {
      d.volume_a = row_volume(*ra), d.volume_b = row_volume(*rb);
      d.drift_a = row_drift(*ra), d.drift_b = row_drift(*rb);
      d.drift_difference = d.drift_b - d.drift_a;
    }
    if (!std::isnan(d.volume_a) && !std::isnan(d.volume_b))
      d.volume_difference = d.volume_a != 0 ? (d.volume_b - d.volume_a) / std::abs(d.volume_a) : d.volume_b - d.volume_a;
    return d;
  }
};

}  // namespace

DiffResult diff_bakes(const std::string& a_path, const std::string& b_path, const DiffOptions& opt) {
  const Side a = open_side(a_path), b = open_side(b_path);
  DiffResult result;
  Comparison cmp{a, b, a_path, b_path, !a.frames.empty() && !b.frames.empty(), a.has_report && b.has_report, result};
  if (!cmp.geometry && !cmp.reports)
    throw InputError(a_path, "", "nothing to compare with " + b_path + " (one side has only frames, the other only a report)");
  double worst_distance = -1, worst_volume = -1;
  for (size_t k : cmp.pair_frames()) {
    const FrameDiff d = cmp.compare(k);
    if (!d.problem.empty()) cmp.differ("frame " + std::to_string(k) + ": " + d.problem);
    if (d.max_distance > opt.tolerance_position) result.within_tolerance = false;
    if (std::abs(d.volume_difference) > opt.tolerance_volume) result.within_tolerance = false;
    if (std::isnan(d.volume_a) != std::isnan(d.volume_b))
      cmp.differ("frame " + std::to_string(k) + ": volume defined on one side only");
    const double dist = std::isnan(d.max_distance) ? -1 : d.max_distance;
    const double vol = std::isnan(d.volume_difference) ? -1 : std::abs(d.volume_difference);
    if (dist > worst_distance || (dist == worst_distance && vol > worst_volume)) {
      worst_distance = dist, worst_volume = vol;
      result.worst_frame = result.frames.size();
    }
    result.frames.push_back(d);
  }
  return result;
}

std::string format_diff_csv(const DiffResult& r) {
  std::string s = "frame,max_distance,rms_distance,volume_a,volume_b,volume_difference,drift_a,drift_b,drift_difference,problem\n";
  for (const FrameDiff& d : r.frames) {
    s += std::to_string(d.frame);
    for (double x : {d.max_distance, d.rms_distance, d.volume_a, d.volume_b, d.volume_difference, d.drift_a, d.drift_b,
                     d.drift_difference}) {
      s += ',';
      append_optional(s, x);
    }
    s += ',' + csv_quoted(d.problem) + '\n';
  }
  return s;
}

void write_diff_csv(const std::string& path, const DiffResult& result) {
  write_file_atomic(path, format_diff_csv(result));
}

}  // namespace volskin
