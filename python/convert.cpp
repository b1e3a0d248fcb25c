#include "convert.h"

#include <pybind11/stl.h>

#include <string>

namespace py = pybind11;
using namespace volskin;

namespace volskin_py {
namespace {

const char* exact_method_name(ExactMethod m) {
  switch (m) {
    case ExactMethod::Fast: return "fast";
    case ExactMethod::FastCgal: return "fast+cgal";
    case ExactMethod::Cgal: return "cgal";
    case ExactMethod::None: break;
  }
  return "";
}

const char* skip_name(CorrectionSkip s) {
  switch (s) {
    case CorrectionSkip::AtTarget: return "at_target";
    case CorrectionSkip::TooLarge: return "too_large";
    case CorrectionSkip::SignFlip: return "sign_flip";
    case CorrectionSkip::NoFreedom: return "no_freedom";
    case CorrectionSkip::Widened: return "widened";
    case CorrectionSkip::None: break;
  }
  return "";
}

void add_quality(const QualityRow& q, py::dict& d) {
  d["share"] = q.share;
  d["idle"] = q.idle;
  d["roughness"] = q.roughness;
  d["tangential"] = q.tangential;
  d["inversions"] = q.inversions;
  d["new_inversions"] = q.new_inversions;
  d["pop"] = q.pop;
  d["max_displacement_ratio"] = q.max_displacement_ratio;
  d["misplaced"] = q.misplaced;
  d["self_intersections"] = q.self_intersections;
  d["new_inversions_base"] = q.new_inversions_base;
}

}  // namespace

py::dict row_dict(const FrameRow& r) {
  py::dict d;
  d["frame"] = r.frame;
  d["time"] = r.time;
  d["rest_volume"] = r.rest_volume;
  d["target_volume"] = r.target_volume;
  d["skinned_volume"] = r.skinned_volume;
  d["corrected_volume"] = r.corrected_volume;
  d["skinned_drift"] = r.skinned_drift;
  d["corrected_drift"] = r.corrected_drift;
  d["exact_volume"] = r.exact_volume;
  d["exact_drift"] = r.exact_drift;
  d["max_displacement"] = r.max_displacement;
  d["rms_displacement"] = r.rms_displacement;
  d["exact_method"] = exact_method_name(r.exact_method);
  if (r.has_quality) add_quality(r.quality, d);
  return d;
}

py::dict component_row_dict(const ComponentRow& r) {
  py::dict d;
  d["target"] = r.target;
  d["skinned"] = r.skinned;
  d["corrected"] = r.corrected;
  d["exact"] = r.exact;
  d["max_displacement"] = r.max_displacement;
  d["sum_sq_displacement"] = r.sum_sq_displacement;
  d["vertices"] = r.vertices;
  d["skip"] = skip_name(r.skip);
  return d;
}

py::dict component_dict(const Component& c) {
  py::dict d;
  d["label"] = c.label;
  d["closed"] = c.closed;
  d["rest_volume"] = c.rest_volume;
  d["rest_area"] = c.rest_area;
  d["welded_vertices"] = c.vertex_count;
  d["triangles"] = c.triangle_count - c.cap_triangles;
  d["cap_triangles"] = c.cap_triangles;
  d["boundary_edges"] = c.boundary_edges;
  d["open_reason"] = c.open_reason;
  return d;
}

py::dict summary_dict(const BakeSummary& s) {
  py::dict d;
  d["clip"] = s.clip_name;
  d["frames"] = s.frames;
  d["first_frame"] = s.first_frame;
  d["measured_frames"] = s.measured_frames;
  d["max_abs_skinned_drift"] = s.max_abs_skinned_drift;
  d["max_abs_drift"] = s.max_abs_drift;
  d["max_abs_exact_drift"] = s.max_abs_exact_drift;
  d["drift_defined"] = s.drift_defined;
  d["seconds"] = s.seconds;
  d["parts"] = s.parts;
  d["closed_parts"] = s.closed_parts;
  d["report_path"] = s.report_path;
  d["output"] = s.output;
  d["warnings"] = s.warnings;
  d["verdict"] = s.verdict;
  d["cgal_checked_frames"] = s.cgal_checked_frames;
  py::list rows;
  for (const FrameRow& r : s.rows) rows.append(row_dict(r));
  d["rows"] = rows;
  return d;
}

py::dict diff_dict(const DiffResult& r) {
  py::dict d;
  d["within_tolerance"] = r.within_tolerance;
  d["differences"] = r.differences;
  d["a_kind"] = r.a_kind;
  d["b_kind"] = r.b_kind;
  d["positions_compared"] = r.positions_compared;
  d["volumes_compared"] = r.volumes_compared;
  d["not_compared"] = r.not_compared;
  d["max_extent"] = r.max_extent;
  d["worst_frame"] = r.frames.empty() ? py::object(py::none()) : py::int_(r.frames[r.worst_frame].frame);
  py::list frames;
  for (const FrameDiff& f : r.frames) {
    py::dict x;
    x["frame"] = f.frame;
    x["max_distance"] = f.max_distance;
    x["rms_distance"] = f.rms_distance;
    x["extent"] = f.extent;
    x["allowed_distance"] = f.allowed_distance;
    x["volume_a"] = f.volume_a;
    x["volume_b"] = f.volume_b;
    x["volume_difference"] = f.volume_difference;
    x["drift_a"] = f.drift_a;
    x["drift_b"] = f.drift_b;
    x["drift_difference"] = f.drift_difference;
    x["problem"] = f.problem;
    frames.append(x);
  }
  d["frames"] = frames;
  return d;
}

}  // namespace volskin_py
