// The bake page's data (report_html/bake_data.h): the report, the frames as
// the folder holds them, and plain LBS evaluated from the input character.
#include "report_html/bake_data.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>

#include "core/file_util.h"
#include "diff/diff_side.h"
#include "formats/vat/vat_reader.h"
#include "mesh/volume.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"
#include "volskin/frame_evaluator.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

// The frames the viewer embeds: at most `most` of the rows, evenly picked, that the folder has.
std::vector<size_t> viewer_rows(const std::vector<FrameRow>& rows, const FrameSource* geometry, size_t most) {
  std::vector<size_t> have;
  if (!geometry) return have;
  const std::vector<size_t> frames = geometry->frames();
  for (size_t i = 0; i < rows.size(); ++i)
    if (std::binary_search(frames.begin(), frames.end(), rows[i].frame)) have.push_back(i);
  if (have.size() <= most || most == 0) return have;
  std::vector<size_t> picked;
  for (size_t j = 0; j < most; ++j) picked.push_back(have[j * (have.size() - 1) / (most - 1 ? most - 1 : 1)]);
  return picked;
}

// Per closed part of `topo`: 6 x the volume of `positions` (3 per glTF vertex).
std::vector<double> part_volumes(const Topology& topo, const std::vector<double>& positions) {
  std::vector<double> welded(3 * topo.welded_count());
  for (uint32_t w = 0; w < topo.welded_count(); ++w)
    for (int c = 0; c < 3; ++c) welded[3 * w + c] = positions[3 * size_t(topo.representative[w]) + c];
  std::vector<double> out;
  for (uint32_t ci : topo.closed_components) {
    const Component& comp = topo.components[ci];
    out.push_back(signed_volume(&topo.component_triangles[3 * size_t(comp.first_triangle)], comp.triangle_count,
                                welded.data()));
  }
  return out;
}

std::vector<float> to_float(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

struct PlainLbs {
  const Character& ch;
  Topology topo;
  const Clip* clip;
  std::unique_ptr<FrameEvaluator> ev;

  PlainLbs(const BakeReportInput& in, const FrameRow& first)
      : ch(*in.character), topo(build_topology(ch, {.close_holes = in.close_holes})),
        clip(find_clip(ch, in.animation)) {
    EvaluatorOptions o;
    o.oracle = false;  // skinned volumes only
    o.reference = in.reference;
    if (o.reference == ReferenceVolume::FirstFrame) {  // the bake's first frame's own volumes
      EvaluatorOptions b;
      b.oracle = false;
      b.reference = ReferenceVolume::Bind;
      FrameEvaluator bind(ch, topo, nullptr, b);
      FrameRow r;
      bind.evaluate(clip, first.time, r);
      for (const ComponentRow& c : bind.components()) o.first_frame_volumes.push_back(c.skinned);
    }
    ev = std::make_unique<FrameEvaluator>(ch, topo, nullptr, o);
  }
};

void add_parts(BakeData& d, PlainLbs& lbs, size_t row, const ObjMesh* frame) {
  const std::vector<ComponentRow>& comps = lbs.ev->components();
  if (d.parts.empty())
    for (uint32_t ci : lbs.topo.closed_components)
      d.parts.push_back({lbs.topo.components[ci].label, std::vector<double>(d.rows.size(), NAN),
                         std::vector<double>(d.rows.size(), NAN)});
  const bool same = frame && frame->positions.size() == lbs.ev->positions().size();
  const std::vector<double> v6 = same ? part_volumes(lbs.topo, frame->positions) : std::vector<double>();
  for (size_t i = 0; i < comps.size() && i < d.parts.size(); ++i) {
    if (comps[i].target == 0) continue;
    d.parts[i].plain[row] = comps[i].skinned / comps[i].target - 1;
    if (same) d.parts[i].corrected[row] = v6[i] / 6 / comps[i].target - 1;
  }
}

// A VAT bake: the texture and the lookup, for the viewer's shader; texture frame j is the j-th row baked.
void add_vat(const std::string& dir, const std::vector<size_t>& shown, ViewerData& v) {
  const VatBake bake = open_vat_bake(dir);
  if (bake.rest.size() != 3 * size_t(v.vertices)) return;
  auto vat = std::make_unique<VatViewerData>();
  vat->exr = read_file(bake.positions_path);
  vat->rest = bake.rest;
  vat->uv = bake.lookup_uv;
  vat->rows_per_frame = bake.layout.rows_per_frame;
  vat->absolute = bake.encoding == VatEncoding::Absolute;
  for (size_t i : shown) vat->texture_frames.push_back(uint32_t(i));
  v.vat = std::move(vat);
}

}  // namespace

bool read_quality_columns(const std::string& path, std::vector<FrameRow>& rows) {
  const std::string text = read_file(path);
  std::vector<std::string> lines;
  for (size_t from = 0; from < text.size();) {
    const size_t to = std::min(text.find('\n', from), text.size());
    lines.push_back(text.substr(from, to - from));
    from = to + 1;
  }
  if (lines.empty()) return false;
  const std::vector<std::string> names = csv_fields(lines[0]), wanted = csv_fields(quality_header());
  std::vector<size_t> col;
  for (const std::string& w : wanted)
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == w) col.push_back(i);
  if (col.size() != wanted.size() || lines.size() < rows.size() + 1) return false;
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::vector<std::string> f = csv_fields(lines[k + 1]);
    double v[11];
    for (size_t c = 0; c < 11; ++c) {
      v[c] = NAN;
      const std::string& s = col[c] < f.size() ? f[col[c]] : std::string();
      if (!s.empty()) std::from_chars(s.data(), s.data() + s.size(), v[c]);
    }
    QualityRow& q = rows[k].quality;
    q = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]};
    rows[k].has_quality = true;
  }
  return true;
}

BakeData gather_bake_data(const BakeReportInput& in) {
  BakeData d;
  const std::string csv = in.report_path.empty() ? (fs::path(in.bake_dir) / kReportFileName).string() : in.report_path;
  d.rows = read_report(csv);
  if (d.rows.empty()) throw InputError(csv, "", "the report has no frames: nothing to show");
  d.has_quality = read_quality_columns(csv, d.rows);
  Side side;
  if (!in.bake_dir.empty()) side = open_side(in.bake_dir);
  if (side.geometry) d.geometry = side.geometry->describe();
  const std::vector<size_t> shown = viewer_rows(d.rows, side.geometry.get(), in.max_viewer_frames);
  std::unique_ptr<PlainLbs> lbs;
  if (in.character) lbs = std::make_unique<PlainLbs>(in, d.rows.front());
  else d.plain_note = "no plain LBS: the bake folder holds only the corrected shapes (give the input character)";
  ViewerData& v = d.viewer;
  const std::vector<size_t> have = side.geometry ? side.geometry->frames() : std::vector<size_t>();
  size_t next = 0;
  for (size_t i = 0; i < d.rows.size(); ++i) {
    const bool show = next < shown.size() && shown[next] == i;
    std::unique_ptr<ObjMesh> frame;
    if ((show || lbs) && std::binary_search(have.begin(), have.end(), d.rows[i].frame))
      frame = std::make_unique<ObjMesh>(side.geometry->read(d.rows[i].frame));
    if (lbs) {
      FrameRow r;
      lbs->ev->evaluate(lbs->clip, d.rows[i].time, r);
      d.plain_drift.push_back(r.skinned_drift);
      add_parts(d, *lbs, i, frame.get());
    }
    if (!show || !frame) continue;
    ++next;
    if (v.frames.empty()) v.vertices = uint32_t(frame->positions.size() / 3), v.triangles = frame->triangles;
    v.frames.push_back(d.rows[i].frame);
    v.times.push_back(d.rows[i].time);
    v.right.push_back(to_float(frame->positions));
    const bool plain = lbs && lbs->ev->positions().size() == frame->positions.size();
    v.left.push_back(plain ? to_float(lbs->ev->positions()) : v.right.back());
    if (lbs && !plain) d.plain_note = "no plain LBS in the viewer: the frames have another vertex count than the input";
  }
  if (!v.frames.empty() && is_vat_folder(in.bake_dir)) add_vat(in.bake_dir, shown, v);
  else if (!v.frames.empty() && !side.geometry->viewer_file().empty())
    v.rig_glb = read_file(side.geometry->viewer_file());
  return d;
}

}  // namespace volskin
