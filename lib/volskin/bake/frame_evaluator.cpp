#include "volskin/frame_evaluator.h"

#include <chrono>
#include <cmath>

#include "bake/frame_checks.h"
#include "correction/target_volume.h"
#include "mesh/exact_volume.h"
#include "mesh/fast_exact_volume.h"
#include "mesh/normals.h"
#include "rig/skinner.h"
#include "rig/skinning.h"
#include "volskin/bake.h"
#include "volskin/errors.h"

namespace volskin {

struct FrameEvaluator::TargetScratch {
  TargetVolumes::Workspace ws;
  JointUse joints;  // for check_joint_transforms
};

struct FrameEvaluator::SkinScratch {
  Skinner::Workspace ws;
};

struct FrameEvaluator::Owned {
  Topology topo;
  std::unique_ptr<VolumeCorrector> corrector;
};

namespace {

bool plain_lbs(const Skinner* skinner) { return !skinner || skinner->options().method == SkinningMethod::Lbs; }

}  // namespace

EvaluatorOptions evaluator_options(const BakeOptions& opt) {
  EvaluatorOptions eo;
  eo.oracle = opt.exact_check != ExactCheck::Off;
  eo.cgal = opt.exact_check == ExactCheck::Cgal;
  eo.reference = opt.reference;
  eo.skinning = opt.skinning;
  if (!eo.skinning.threads) eo.skinning.threads = opt.threads;
  eo.correction = opt.correction;
  eo.close_holes = opt.close_holes;
  return eo;
}

std::unique_ptr<FrameEvaluator::Owned> FrameEvaluator::build(const Character& ch, const EvaluatorOptions& options) {
  validate(options.correction);
  auto owned = std::make_unique<Owned>(Owned{build_topology(ch, {.close_holes = options.close_holes}), nullptr});
  if (options.correction.method != CorrectionMethod::None)
    owned->corrector = std::make_unique<VolumeCorrector>(ch, owned->topo, options.correction);
  return owned;
}

FrameEvaluator::FrameEvaluator(const Character& ch, const EvaluatorOptions& options)
    : FrameEvaluator(ch, build(ch, options), options) {}

// `owned` outlives the delegation: its topology and corrector stay where they are when it moves.
FrameEvaluator::FrameEvaluator(const Character& ch, std::unique_ptr<Owned> owned, const EvaluatorOptions& options)
    : FrameEvaluator(ch, owned->topo, owned->corrector.get(), options) {
  owned_ = std::move(owned);
}

FrameEvaluator::FrameEvaluator(const Character& ch, const Topology& topo, const VolumeCorrector* corrector,
                               const EvaluatorOptions& options)
    : ch_(ch), topo_(topo), corrector_(corrector), options_(options), pose_(make_pose(ch)) {
  if (options.reference == ReferenceVolume::FirstFrame &&
      options.first_frame_volumes.size() != topo.closed_components.size())
    throw OptionError("first_frame_volumes", "the first-frame reference needs one volume per closed part (" +
                                                 std::to_string(topo.closed_components.size()) + "), not " +
                                                 std::to_string(options.first_frame_volumes.size()));
  if (!options.skinner && options.skinning.method != SkinningMethod::Lbs) {
    own_skinner_ = std::make_unique<Skinner>(ch, options.skinning);
    options_.skinner = own_skinner_.get();
  }
  positions_.resize(size_t(ch.vertex_count()) * 3);
  normals_.resize(positions_.size());
  welded_.resize(size_t(topo.welded_count()) * 3);
  exact_.assign(topo.closed_components.size(), NAN);
  components_.resize(topo.closed_components.size());
  closed_index_.assign(topo.components.size(), UINT32_MAX);
  for (size_t i = 0; i < topo.closed_components.size(); ++i) closed_index_[topo.closed_components[i]] = uint32_t(i);
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const uint32_t c = topo.welded_component[topo.weld[v]];
    if (c != UINT32_MAX && closed_index_[c] != UINT32_MAX) ++components_[closed_index_[c]].vertices;
  }
  targets_ = std::make_unique<TargetVolumes>(ch, topo, options.reference, options.first_frame_volumes);
  target_scratch_ = std::make_unique<TargetScratch>(TargetScratch{targets_->make_workspace(), joint_use(ch)});
  if (corrector) workspace_ = std::make_unique<VolumeCorrector::Workspace>(corrector->make_workspace());
  if (options.oracle && options.cgal) oracle_ = std::make_unique<ExactVolume>(topo);
  if (options.oracle && !options.cgal) {
    // Truncated like CGAL's to_double, so that both give the same doubles.
    fast_exact_ = std::make_unique<FastExactVolume>(Rounding::TowardZero);
    for (uint32_t ci : topo.closed_components)
      exact_ranges_.push_back({topo.components[ci].first_triangle, topo.components[ci].triangle_count});
  }
  deltas_.assign(options.bind_deltas ? positions_.size() : 0, 0.0);
  if (!plain_lbs(options_.skinner))
    skin_scratch_ = std::make_unique<SkinScratch>(SkinScratch{options_.skinner->make_workspace()});
  if (options.keep_lbs || !plain_lbs(options_.skinner)) lbs_.resize(positions_.size());
  if (options.keep_base) base_.resize(positions_.size());
}

FrameEvaluator::~FrameEvaluator() = default;

const std::vector<double>& FrameEvaluator::normals() {
  if (!normals_valid_)
    compute_vertex_normals(topo_, ch_.triangles.data(), ch_.triangle_count(), positions_.data(), normal_scratch_,
                           normals_.data());
  normals_valid_ = true;
  return normals_;
}

void FrameEvaluator::evaluate(const Clip* clip, double time, FrameRow& row) {
  normals_valid_ = false;
  sample_clip(ch_, clip, time, pose_);
  evaluate_skeleton(ch_, pose_);
  // Bad input, never numbers for CGAL or the file: a transform or coordinate
  // that is not finite or would make the volumes overflow.
  check_joint_transforms(ch_, pose_, target_scratch_->joints, time);
  skin();
  check_coordinates(ch_, positions_.data(), kMaxMagnitude, time, "skins to",
                    "beyond 1e+60: its joints' transforms or morph weights are too large");
  gather_welded(topo_, positions_.data(), welded_.data());
  joint_determinants(ch_, pose_, target_scratch_->ws.dets.data());
  set_targets_and_correct();
  double max_sq = 0, sum_sq = 0;
  apply_correction(max_sq, sum_sq);
  if (options_.bind_deltas && !plain_lbs(options_.skinner)) base_offsets_to_bind_space();
  if (options_.quantize) {
    // What the file holds (float32 for glb): measure that, not the doubles.
    options_.quantize(positions_.data());
    check_coordinates(ch_, positions_.data(), kMaxMagnitude, time, "is written as",
                      "the output's number format cannot hold it: float32 ends at 3.4e+38");
    gather_welded(topo_, positions_.data(), welded_.data());
  }
  // The written frame's volume, once: unchanged from the skinned one when
  // nothing moved and nothing was rounded.
  const size_t nc = topo_.closed_components.size();
  for (size_t i = 0; i < nc; ++i)
    components_[i].corrected = corrector_ || options_.quantize
                                   ? component_volume(topo_, topo_.components[topo_.closed_components[i]], welded_.data())
                                   : components_[i].skinned;
  fill_row(time, max_sq, sum_sq, row);
}

void FrameEvaluator::skin() {
  const bool lbs_base = plain_lbs(options_.skinner);
  if (lbs_base) skin_positions(ch_, pose_, positions_.data());
  else options_.skinner->skin(pose_, skin_scratch_->ws, positions_.data());
  if (!base_.empty()) std::copy(positions_.begin(), positions_.end(), base_.begin());
  if (lbs_.empty()) return;
  if (lbs_base) {
    std::copy(positions_.begin(), positions_.end(), lbs_.begin());
    return;
  }
  // Plain LBS's volume beside the base's: what a user compares against.
  skin_positions(ch_, pose_, lbs_.data());
  gather_welded(topo_, lbs_.data(), welded_.data());
  lbs_volume_ = 0;
  for (uint32_t ci : topo_.closed_components) lbs_volume_ += component_volume(topo_, topo_.components[ci], welded_.data());
}

// The rig plays over glTF's LBS: every vertex's offset of the final shape from
// plain LBS (the base skinning's own change included, on open parts too) goes
// to bind space.
void FrameEvaluator::base_offsets_to_bind_space() {
  damped_ = 0;
  const uint32_t nv = ch_.vertex_count();
  for (uint32_t v = 0; v < nv; ++v) {
    const double* p = positions_.data() + size_t(v) * 3;
    const double* q = lbs_.data() + size_t(v) * 3;
    const double u[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    if (u[0] == 0 && u[1] == 0 && u[2] == 0) continue;
    if (!bind_space_delta(ch_, pose_, v, u, deltas_.data() + size_t(v) * 3)) ++damped_;
    delta_vertices_.push_back(v);
  }
}

void FrameEvaluator::set_targets_and_correct() {
  for (size_t i = 0; i < topo_.closed_components.size(); ++i) {
    const size_t ci = topo_.closed_components[i];
    ComponentRow& r = components_[i];
    r.skinned = component_volume(topo_, topo_.components[ci], welded_.data());
    r.target = targets_->target(i, pose_, target_scratch_->ws);
    r.skip = corrector_ ? corrector_->correct(ci, r.target, pose_, welded_.data(), *workspace_, r.skinned)
                        : CorrectionSkip::None;
    r.max_displacement = r.sum_sq_displacement = 0;
  }
}

// Every copy of a corrected welded vertex takes the corrected position, so
// seams stay shut; vertices of open components keep their skinned positions.
void FrameEvaluator::apply_correction(double& max_sq, double& sum_sq) {
  for (uint32_t v : delta_vertices_) deltas_[size_t(v) * 3] = deltas_[size_t(v) * 3 + 1] = deltas_[size_t(v) * 3 + 2] = 0;
  delta_vertices_.clear();
  damped_ = 0;
  if (!corrector_) return;
  const bool lbs_base = plain_lbs(options_.skinner);
  const uint32_t nv = ch_.vertex_count();
  for (uint32_t v = 0; v < nv; ++v) {
    const uint32_t w = topo_.weld[v];
    const uint32_t c = topo_.welded_component[w];
    if (c == UINT32_MAX || closed_index_[c] == UINT32_MAX) continue;
    double* p = positions_.data() + size_t(v) * 3;
    const double* q = welded_.data() + size_t(w) * 3;
    const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (options_.bind_deltas && d2 > 0 && lbs_base) {
      const double u[3] = {dx, dy, dz};
      if (!bind_space_delta(ch_, pose_, v, u, deltas_.data() + size_t(v) * 3)) ++damped_;
      delta_vertices_.push_back(v);
    }
    p[0] = q[0], p[1] = q[1], p[2] = q[2];
    ComponentRow& r = components_[closed_index_[c]];
    r.sum_sq_displacement += d2;
    r.max_displacement = std::max(r.max_displacement, d2);
    sum_sq += d2;
    max_sq = std::max(max_sq, d2);
  }
  for (ComponentRow& r : components_) r.max_displacement = std::sqrt(r.max_displacement);
}

void FrameEvaluator::fill_row(double time, double max_sq, double sum_sq, FrameRow& row) {
  const size_t nc = topo_.closed_components.size();
  row.time = time;
  row.rest_volume = row.target_volume = row.skinned_volume = row.corrected_volume = 0;
  for (size_t i = 0; i < nc; ++i) {
    row.rest_volume += topo_.components[topo_.closed_components[i]].rest_volume;
    row.target_volume += components_[i].target;
    row.skinned_volume += components_[i].skinned;
    row.corrected_volume += components_[i].corrected;
  }
  // Bounded coordinates keep these finite; a morph weight of 1e300 on a joint
  // scaled by 1e-300 could still overflow the reference volume.
  for (double v : {row.target_volume, row.skinned_volume, row.corrected_volume})
    if (!std::isfinite(v))
      throw InputError(ch_.source, "", "the volumes at t = " + std::to_string(time) +
                                           " s overflow (a morph weight or joint transform is too large)");
  row.max_displacement = std::sqrt(max_sq);
  row.rms_displacement = ch_.vertex_count() ? std::sqrt(sum_sq / ch_.vertex_count()) : 0;
  const bool measurable = row.target_volume != 0 && nc > 0;
  row.skinned_drift = measurable ? row.skinned_volume / row.target_volume - 1 : NAN;
  row.corrected_drift = measurable ? row.corrected_volume / row.target_volume - 1 : NAN;
  row.lbs_drift = measurable && !std::isnan(lbs_volume_) ? lbs_volume_ / row.target_volume - 1 : NAN;
  if (oracle_ || fast_exact_) {
    // The written coordinates are these numbers exactly: shortest round-trip
    // text for OBJ, float32 (rounded above) for glb.
    const auto start = std::chrono::steady_clock::now();
    row.exact_volume = oracle_ ? oracle_->compute(welded_.data(), exact_.data())
                               : fast_exact_->compute(topo_.component_triangles.data(), exact_ranges_.data(),
                                                      exact_ranges_.size(), welded_.data(), topo_.welded_count(),
                                                      exact_.data());
    exact_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    row.exact_method = oracle_ ? ExactMethod::Cgal : ExactMethod::Fast;
    row.exact_drift = measurable ? row.exact_volume / row.target_volume - 1 : NAN;
    for (size_t i = 0; i < nc; ++i) components_[i].exact = exact_[i];
  } else {
    row.exact_volume = row.exact_drift = NAN;
    row.exact_method = ExactMethod::None;
  }
}

}  // namespace volskin
