// What VolumeCorrector precomputes on the rest mesh, and the solvers that use
// it per frame (solve_axis.cpp, solve_normal.cpp).
#pragma once

#include <memory>
#include <vector>

#include "correction/bend.h"
#include "correction/contact.h"
#include "correction/joint_regions.h"
#include "correction/smooth_system.h"
#include "volskin/correction.h"

namespace volskin {

/// Triangles bound wholly to one joint move by one affine map A p + t, so their
/// volume is a closed form of the joint's matrix (see fixed_volume6).
struct RigidGroup {
  uint32_t joint;
  double s0;    // sum over its triangles of det[p1, p2, p3] (rest, relative to origin_rest)
  double n[3];  // sum of p1 x p2 + p2 x p3 + p3 x p1
};

/// One closed component, as the solvers see it.
struct CorrectorPart {
  int instance = -1;
  uint32_t origin_vertex = 0;          // welded id whose position is the frame's origin
  double origin_rest[3] = {0, 0, 0};
  std::vector<uint32_t> active;        // welded ids with gamma > 0
  std::vector<uint32_t> touched;       // welded ids of active_tris
  std::vector<uint32_t> active_tris;   // triangles with an active corner
  std::vector<uint32_t> fixed_tris;    // other triangles not bound to one single joint
  std::vector<uint32_t> rigid_tris;    // triangles bound wholly to one joint (explicit fallback)
  std::vector<RigidGroup> rigid;
  std::unique_ptr<SmoothSystem> smooth;  // Smooth only
  JointRegions regions;                  // Smooth only (one region unless VolumeConstraint::Region)
  BendPairs bend;                        // Smooth only: the free vertices' main-joint pairs
  std::vector<uint32_t> region_corner_free;  // Smooth: per corner of regions.triangles, its free index or UINT32_MAX
  std::vector<uint32_t> active_corner_free;  // Smooth: per corner of active_tris, its free index or UINT32_MAX
  std::vector<double> free_rest_area;        // Smooth: per free vertex, a third of its active triangles' rest area
  ContactPlanes contact;                     // Smooth with CorrectionOptions::contact
  std::unique_ptr<CorrectorPart> wide;   // Smooth only: the whole part free, for the uniform fallback
};

struct VolumeCorrector::Impl {
  const Character& ch;
  const Topology& topo;
  CorrectionOptions options;
  std::vector<double> gamma;        // per welded vertex
  std::vector<double> uniform;      // Smooth only: 1 per welded vertex (the fallback's gamma)
  std::vector<CorrectorPart> parts;  // per component (empty for open ones)
  std::vector<std::string> warnings;

  /// AtTarget, SignFlip or TooLarge when `current` should not be moved to `target`.
  CorrectionSkip admissible(double current, double target) const;
  /// 6 x the frame's volume of the part's triangles that no free vertex touches.
  double fixed_volume6(const CorrectorPart& part, const Pose& pose, const double* welded, const double* origin) const;
  CorrectionSkip solve_axis(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                            Workspace& ws) const;
  CorrectionSkip solve_normal(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                              Workspace& ws) const {
    return solve_normal(part, target, pose, welded, ws, gamma);
  }
  CorrectionSkip solve_normal(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                              Workspace& ws, const std::vector<double>& weights) const;
  CorrectionSkip solve_smooth(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                              Workspace& ws) const;
};

/// Per free vertex of a smooth part, a third of the area of its active
/// triangles with positions `pos`.
std::vector<double> free_areas(const CorrectorPart& part, const double* pos);
void free_areas(const CorrectorPart& part, const double* pos, double* area);

/// gamma per welded vertex: 1 (uniform) or joint_gamma of its largest weight,
/// then `options.smooth_iterations` Laplacian smoothing steps over the rest mesh.
/// Painted weightings read the attribute from the character's document; notes go to `warnings`.
std::vector<double> vertex_gamma(const Character& ch, const Topology& topo, const CorrectionOptions& options,
                                 std::vector<std::string>& warnings);

}  // namespace volskin
