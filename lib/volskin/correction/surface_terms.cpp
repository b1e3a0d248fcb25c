#include "correction/surface_terms.h"

#include <cmath>

#include "mesh/normals.h"
#include "mesh/volume.h"

namespace volskin {
namespace {

double det(const double* a, const double* b, const double* c) {
  return triple_product(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]);
}

}  // namespace

void free_vertex_normals(const CorrectorPart& part, const double* welded, double* n) {
  for (uint32_t w : part.touched) n[w * 3] = n[w * 3 + 1] = n[w * 3 + 2] = 0;
  add_face_normals(part.active_tris.data(), part.active_tris.size() / 3, welded, nullptr, n);
  for (uint32_t w : part.active) {
    double* nv = n + size_t(w) * 3;
    const double len = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (len > 0) nv[0] /= len, nv[1] /= len, nv[2] /= len;
  }
}

double gradient_and_volume6(const CorrectorPart& part, const double* welded, const double* origin, double* g,
                            double start) {
  const uint32_t* tris = part.active_tris.data();
  const size_t count = part.active_tris.size() / 3;
  for (uint32_t w : part.touched) g[w * 3] = g[w * 3 + 1] = g[w * 3 + 2] = 0;
  // Full gradient 6 v_i = 6 (V^YZ_i, V^XZ_i, V^XY_i) and 6 x the volume.
  double volume6 = start;
  for (size_t t = 0; t < count; ++t) {
    const uint32_t idx[3] = {tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2]};
    double p[3][3];
    for (int e = 0; e < 3; ++e)
      for (int a = 0; a < 3; ++a) p[e][a] = welded[idx[e] * 3 + uint32_t(a)] - origin[a];
    for (int e = 0; e < 3; ++e) {
      const double* pj = p[(e + 1) % 3];
      const double* pk = p[(e + 2) % 3];
      double* gv = g + size_t(idx[e]) * 3;
      gv[0] += pj[1] * pk[2] - pj[2] * pk[1];
      gv[1] += pj[2] * pk[0] - pj[0] * pk[2];
      gv[2] += pj[0] * pk[1] - pj[1] * pk[0];
    }
    volume6 += triple_product(p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1], p[2][2]);
  }
  return volume6;
}

void volume6_polynomial(const CorrectorPart& part, const double* welded, const double* origin, const double* d,
                        double* c) {
  const uint32_t* tris = part.active_tris.data();
  const size_t count = part.active_tris.size() / 3;
  c[0] = c[1] = c[2] = c[3] = 0;
  for (size_t t = 0; t < count; ++t) {
    double p[3][3], q[3][3];
    for (int e = 0; e < 3; ++e)
      for (int a = 0; a < 3; ++a) {
        const size_t i = size_t(tris[t * 3 + size_t(e)]) * 3 + size_t(a);
        p[e][a] = welded[i] - origin[a];
        q[e][a] = d[i];
      }
    c[0] += det(p[0], p[1], p[2]);
    c[1] += det(q[0], p[1], p[2]) + det(p[0], q[1], p[2]) + det(p[0], p[1], q[2]);
    c[2] += det(p[0], q[1], q[2]) + det(q[0], p[1], q[2]) + det(q[0], q[1], p[2]);
    c[3] += det(q[0], q[1], q[2]);
  }
}

void free_areas(const CorrectorPart& part, const double* pos, double* area) {
  std::fill(area, area + part.smooth->free().size(), 0.0);
  for (size_t t = 0; t * 3 < part.active_tris.size(); ++t) {
    const double* a = pos + size_t(part.active_tris[t * 3]) * 3;
    const double* b = pos + size_t(part.active_tris[t * 3 + 1]) * 3;
    const double* c = pos + size_t(part.active_tris[t * 3 + 2]) * 3;
    const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
    const double third = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 6;
    for (int k = 0; k < 3; ++k)
      if (const uint32_t fi = part.active_corner_free[t * 3 + size_t(k)]; fi != UINT32_MAX) area[fi] += third;
  }
}

std::vector<double> free_areas(const CorrectorPart& part, const double* pos) {
  std::vector<double> area(part.smooth->free().size());
  free_areas(part, pos, area.data());
  return area;
}

}  // namespace volskin
