// The oracle: CGAL's exact volume (Exact_predicates_exact_constructions_kernel)
// of closed components, on the coordinates exactly as written. The only file
// that includes CGAL.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "volskin/topology.h"

namespace volskin {

class ExactVolume {
public:
  /// Builds a CGAL Surface_mesh for every closed component of `topo` (once).
  explicit ExactVolume(const Topology& topo);
  ~ExactVolume();
  ExactVolume(const ExactVolume&) = delete;
  ExactVolume& operator=(const ExactVolume&) = delete;

  /// Exact volume of each closed component (in topo.closed_components order)
  /// with welded positions `welded` (3 doubles per welded vertex), each rounded
  /// to double into `per_component`; returns the exact total rounded to double.
  /// Not thread-safe: one ExactVolume per thread.
  double compute(const double* welded, double* per_component);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
