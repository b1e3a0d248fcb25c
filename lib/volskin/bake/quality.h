// How a correction looks, in numbers (the shape issue's measures), per frame,
// on the welded mesh, with u = final position - plain LBS position:
//  - share:      sum |u| on joint-region vertices (w_max < 0.9) / sum |u|
//  - idle:       sum |u| on vertices whose two main joints did not bend relative
//                to each other (relative rotation < 5 degrees; one joint: none) / sum |u|
//  - roughness:  |L u| / |u|, L the uniform Laplacian of the welded rest mesh
//  - tangential: sum |u - (u.n) n| / sum |u|, n the plain LBS frame's vertex normal
//  - inversions: triangles whose normal opposes their rest normal turned by the
//                blended joint rotation; new inversions: those the plain LBS frame
//                had not inverted
//  - new inversions (base): those the configuration's own base skinning
//                (before the correction) had not inverted
//  - pop:        max_i |u_k,i - u_k-1,i| / rest bounding-box diagonal
//  - max |u| / rest bounding-box diagonal
//  - misplaced:  how far each joint region is from its rest volume, against
//                plain LBS (bake/misplaced_volume.h)
//  - self_intersections: intersecting triangle pairs of the written frame
//                (every part's real triangles together, so a limb through the
//                body counts) minus those of the rest pose
// The ratios are NaN where u = 0 (nothing moved).
#pragma once

#include <cstdint>
#include <vector>

#include "bake/misplaced_volume.h"
#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace volskin {

class QualityMeter {
public:
  /// Precomputes the rest-mesh data (main joints, Laplacian, rest normals).
  /// `ch` and `topo` must outlive the meter.
  QualityMeter(const Character& ch, const Topology& topo);

  struct Workspace {
    std::vector<double> u, lbs, final_, base, normals, rotations, scratch, centres;
  };
  Workspace make_workspace() const;

  /// Measures one frame: `lbs`, `base` and `final` are glTF-order positions
  /// (3 per vertex) of plain LBS, of the base skinning before the correction
  /// (null: LBS) and of the written frame, `pose` its pose.
  /// `previous_u`: the previous frame's u (ws.u of its measure), or null for
  /// the first frame (pop then 0). Leaves this frame's u in ws.u.
  void measure(const Pose& pose, const double* lbs, const double* base, const double* final_positions,
               const std::vector<double>* previous_u, Workspace& ws, QualityRow& row) const;
  /// Only u (ws.u), for the next frame's pop.
  void displacement(const double* lbs, const double* final_positions, Workspace& ws) const;

  double diagonal() const { return diagonal_; }

private:
  void joint_rotations(const Pose& pose, double* quats) const;
  void count_inversions(const Workspace& ws, QualityRow& row) const;

  const Character& ch_;
  const Topology& topo_;
  double diagonal_ = 0;
  std::vector<uint8_t> joint_region_;          // per welded vertex: w_max < 0.9
  std::vector<uint32_t> main_joints_;          // per welded vertex: the two largest-weight joints
  std::vector<uint32_t> adjacency_start_, adjacency_;  // welded neighbours (CSR)
  std::vector<double> rest_normals_;           // per component triangle, unit
  std::vector<uint32_t> real_triangles_;       // every component's, caps left out
  size_t rest_self_intersections_ = 0;
  MisplacedVolume misplaced_;
};

}  // namespace volskin
