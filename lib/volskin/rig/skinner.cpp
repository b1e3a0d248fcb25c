// The Skinner's rest-time set-up and per-joint decomposition, and the
// one-off calls of volskin/skinning.h.
#include "rig/skinner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "rig/cor_centers.h"
#include "rig/skinning.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

void check_cor_options(const SkinningOptions& options) {
  if (!(options.cor_sigma > 0) || !std::isfinite(options.cor_sigma))
    throw OptionError("skinning.cor_sigma", "must be a positive number");
  if (!(options.cor_subdivision > 0) || !std::isfinite(options.cor_subdivision))
    throw OptionError("skinning.cor_subdivision", "must be a positive number");
}

}  // namespace

Skinner::Skinner(const Character& ch, const SkinningOptions& options) : ch_(ch), options_(options) {
  if (options_.method == SkinningMethod::Lbs) return;
  if (options_.method == SkinningMethod::Cor) check_cor_options(options_);
  find_main_influences();
  if (options_.method != SkinningMethod::Cor) return;
  const auto start = std::chrono::steady_clock::now();
  compute_centers();
  precompute_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Skinner::Skinner(const Character& ch, const SkinningOptions& options, std::vector<double> centers)
    : ch_(ch), options_(options), centers_(std::move(centers)) {
  if (options_.method != SkinningMethod::Cor)
    throw OptionError("skinning.method", "precomputed centres of rotation are for CoR skinning");
  if (centers_.size() != size_t(ch.vertex_count()) * 3)
    throw OptionError("skinning.centers", "must hold 3 coordinates per vertex (" +
                                              std::to_string(size_t(ch.vertex_count()) * 3) + "), not " +
                                              std::to_string(centers_.size()));
  if (!std::all_of(centers_.begin(), centers_.end(), [](double x) { return std::isfinite(x); }))
    throw OptionError("skinning.centers", "must be finite numbers");
  find_main_influences();
}

void Skinner::find_main_influences() {
  const size_t width = size_t(ch_.influences_per_vertex);
  main_.resize(ch_.vertex_count());
  for (uint32_t v = 0; v < ch_.vertex_count(); ++v) {
    const double* w = ch_.influence_weights.data() + size_t(v) * width;
    uint32_t best = 0, used = 0;
    for (uint32_t k = 0; k < width; ++k) {
      used += w[k] != 0;
      if (w[k] > w[best]) best = k;
    }
    // No weight at all: only in hand-built characters (the loader refuses it).
    main_[v] = used == 0 ? kSingleInfluence | kNoInfluence
                         : best | (used == 1 && w[best] == 1 ? kSingleInfluence : 0);
  }
}

Skinner::Workspace Skinner::make_workspace() const {
  Workspace ws;
  ws.joints.assign(size_t(ch_.joint_count) * Workspace::kStride, 0.0);
  ws.same_as.assign(size_t(ch_.joint_count), 0);
  return ws;
}

void Skinner::skin(const Pose& pose, Workspace& ws, double* out) const {
  if (options_.method == SkinningMethod::Lbs) {
    skin_positions(ch_, pose, out);
    return;
  }
  decompose(pose, ws);
  skin_decomposed(pose, ws, out);
}

void Skinner::decompose(const Pose& pose, Workspace& ws) const {
  for (int j = 0; j < ch_.joint_count; ++j) {
    const double* m = pose.joint_matrices.data() + size_t(j) * 12;
    double* rec = ws.joint(size_t(j));
    double r[9], s[9];
    polar_decomposition(m, r, s);
    double* q = rec + Workspace::kReal;
    rotation_to_quat(r, q);
    // Dual part 0.5 * (t, 0) * q: the rigid motion p -> R p + t.
    const double tx = m[9], ty = m[10], tz = m[11];
    double* d = rec + Workspace::kDual;
    d[0] = 0.5 * (q[3] * tx + ty * q[2] - tz * q[1]);
    d[1] = 0.5 * (q[3] * ty + tz * q[0] - tx * q[2]);
    d[2] = 0.5 * (q[3] * tz + tx * q[1] - ty * q[0]);
    d[3] = -0.5 * (tx * q[0] + ty * q[1] + tz * q[2]);
    double* st = rec + Workspace::kStretch;
    st[0] = s[0], st[1] = s[4], st[2] = s[8], st[3] = s[3], st[4] = s[6], st[5] = s[7], st[6] = 0, st[7] = 0;
    std::copy(m, m + 12, rec + Workspace::kMatrix);
    ws.same_as[size_t(j)] = uint32_t(j);
    for (int k = 0; k < j; ++k)
      if (std::memcmp(m, pose.joint_matrices.data() + size_t(k) * 12, 12 * sizeof(double)) == 0) {
        ws.same_as[size_t(j)] = ws.same_as[size_t(k)];
        break;
      }
  }
}

void Skinner::compute_centers() {
  CorCenters c = compute_cor_centers(ch_, options_);
  centers_ = std::move(c.centers);
  center_groups_ = c.groups;
  center_entries_ = c.entries;
}

// ---------------------------------------------------------------------------
// The one-off calls

void skin_lbs(const Character& ch, const Pose& pose, double* out) { skin_positions(ch, pose, out); }

void skin_dqs(const Character& ch, const Pose& pose, double* out) {
  const Skinner skinner(ch, {.method = SkinningMethod::Dqs});
  Skinner::Workspace ws = skinner.make_workspace();
  skinner.skin(pose, ws, out);
}

std::vector<double> cor_centers(const Character& ch, const SkinningOptions& options) {
  SkinningOptions o = options;
  o.method = SkinningMethod::Cor;
  check_cor_options(o);
  return compute_cor_centers(ch, o).centers;
}

void skin_cor(const Character& ch, const Pose& pose, const std::vector<double>& centers, double* out) {
  const Skinner skinner(ch, {.method = SkinningMethod::Cor}, centers);
  Skinner::Workspace ws = skinner.make_workspace();
  skinner.skin(pose, ws, out);
}

}  // namespace volskin
