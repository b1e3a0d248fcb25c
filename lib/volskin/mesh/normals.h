// Vertex normals from face normals, on plain arrays: the one implementation used
// by the written frames and by the normal-direction correction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volskin {

struct Topology;

/// Adds each triangle's normal cross(b - a, c - a) (twice its area, so larger
/// triangles count more) to the 3-double accumulator of each of its corners:
/// `acc + 3 * slot[corner]`, or `acc + 3 * corner` when `slot` is null.
/// `triangles`: `count` index triples into `positions` (3 doubles per vertex).
void add_face_normals(const uint32_t* triangles, size_t count, const double* positions, const uint32_t* slot,
                      double* acc);

/// Unit normals of the written vertices: face normals summed over each normal
/// group of `topo` (copies of a welded vertex that the input gave the same
/// normal), zero where every adjacent triangle is degenerate. `triangles`:
/// glTF-order vertex triples; `positions`, `normals`: 3 doubles per vertex
/// (topo.weld.size() vertices); `scratch` is resized on first use, then reused.
void compute_vertex_normals(const Topology& topo, const uint32_t* triangles, size_t triangle_count,
                            const double* positions, std::vector<double>& scratch, double* normals);

}  // namespace volskin
