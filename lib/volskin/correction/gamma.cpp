// Who moves: gamma per welded vertex, from the skin weights.
#include <algorithm>
#include <cmath>

#include "correction/corrector_impl.h"
#include "gltf/vertex_scalar.h"

namespace volskin {

double joint_gamma(double w_max, double p, double q) {
  const double base = 1 - std::pow(std::min(1.0, std::max(0.0, w_max)), q);
  return base <= 0 ? 0.0 : std::pow(base, p);
}

std::vector<double> vertex_gamma(const Character& ch, const Topology& topo, const CorrectionOptions& options,
                                 std::vector<std::string>& warnings) {
  const uint32_t nw = topo.welded_count();
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<double> gamma(nw, 1.0);
  const bool joint = options.weighting == Weighting::Joint || options.weighting == Weighting::JointTimesAttribute;
  const bool painted = options.weighting == Weighting::Attribute || options.weighting == Weighting::JointTimesAttribute;
  if (joint)
    for (uint32_t w = 0; w < nw; ++w) {
      const uint32_t v = topo.representative[w];
      double wmax = 0;
      for (size_t k = 0; k < width; ++k) wmax = std::max(wmax, ch.influence_weights[v * width + k]);
      gamma[w] = joint_gamma(wmax, options.p, options.q);
    }
  if (painted) {
    // Seam copies share a welded vertex: it takes its representative's paint.
    const std::vector<double> paint = read_vertex_scalar(ch, options.gamma_attribute, 1.0, warnings);
    size_t outside = 0;
    double lo = 0, hi = 1;
    for (double x : paint) {
      outside += x < 0 || x > 1;
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    if (outside)  // said, not clamped silently: a painted map in another range is a mistake worth seeing
      warnings.push_back(std::to_string(outside) + " vertices have " + options.gamma_attribute + " outside [0, 1] (from " +
                         std::to_string(lo) + " to " + std::to_string(hi) + "): clamped to [0, 1]");
    for (uint32_t w = 0; w < nw; ++w) gamma[w] *= std::min(1.0, std::max(0.0, paint[topo.representative[w]]));
  }
  if (options.smooth_iterations <= 0) return gamma;
  // Jacobi iterations of the umbrella Laplacian on the welded rest mesh:
  // gamma <- (gamma + mean of neighbours) / 2. Spreads the correction smoothly
  // around joints instead of ending in a step where w_max reaches 1.
  std::vector<double> next(nw), sum(nw);
  std::vector<uint32_t> degree(nw);
  const auto& t = topo.component_triangles;
  for (int it = 0; it < options.smooth_iterations; ++it) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(degree.begin(), degree.end(), 0u);
    for (size_t i = 0; i + 2 < t.size(); i += 3)
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = t[i + size_t(e)], b = t[i + size_t((e + 1) % 3)];
        sum[a] += gamma[b], ++degree[a];
        sum[b] += gamma[a], ++degree[b];
      }
    for (uint32_t w = 0; w < nw; ++w) next[w] = degree[w] ? 0.5 * (gamma[w] + sum[w] / degree[w]) : gamma[w];
    gamma.swap(next);
  }
  return gamma;
}

}  // namespace volskin
