// The linear system of the smooth correction, per closed part, built and
// factored once from the rest mesh: with rho the displacement along the
// normals of the free vertices F (gamma > 0; the others stay fixed),
//   minimise  sum rho_i^2 / gamma_i + mu |L rho|^2   s.t. the volume constraints,
// so each constraint's direction is K^-1 b with
//   K = diag(1 / gamma_F) + mu L_F^T L_F,
// L the uniform (umbrella) Laplacian of the welded part, L_F its free columns:
// rho is zero outside F, so the bulge fades smoothly into the fixed vertices.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "volskin/topology.h"

namespace volskin {

class SmoothSystem {
public:
  /// `gamma`: per welded vertex; `mu` >= 0. The free vertices are the part's
  /// welded vertices with gamma > 0, in component order.
  SmoothSystem(const Topology& topo, const Component& c, const std::vector<double>& gamma, double mu);
  ~SmoothSystem();
  SmoothSystem(SmoothSystem&&) noexcept;
  SmoothSystem& operator=(SmoothSystem&&) noexcept;

  /// Free welded vertices; the system's unknown i is free()[i].
  const std::vector<uint32_t>& free() const { return free_; }
  /// Neighbours of free vertex i (welded ids, over the part's real triangles):
  /// neighbours()[neighbour_start()[i] .. neighbour_start()[i + 1]).
  const std::vector<uint32_t>& neighbour_start() const { return neighbour_start_; }
  const std::vector<uint32_t>& neighbours() const { return neighbours_; }
  /// x <- K^-1 x; x and `scratch` of size free().size(). Thread-safe.
  void solve(double* x, double* scratch) const;

private:
  struct Factor;
  std::vector<uint32_t> free_;
  std::vector<uint32_t> neighbour_start_, neighbours_;
  std::unique_ptr<Factor> factor_;
};

}  // namespace volskin
