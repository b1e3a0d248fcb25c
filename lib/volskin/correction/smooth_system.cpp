#include "correction/smooth_system.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <stdexcept>

#include "volskin/errors.h"

namespace volskin {

// K = P^T L L^T P, the Cholesky factor L kept as plain compressed columns
// (diagonal first in each column) so that a solve is two loops over arrays.
struct SmoothSystem::Factor {
  std::vector<int> perm;            // (P x)[i] = x[perm[i]]
  std::vector<int> col_start, row;  // L in compressed sparse columns
  std::vector<double> value;
};

namespace {

// The part's welded vertices, local ids, and the uniform Laplacian's rows:
// (L x)_i = x_i - mean of its neighbours over the part's real triangles.
struct PartGraph {
  std::vector<uint32_t> vertices;             // welded ids
  std::vector<std::vector<uint32_t>> neighbours;  // local ids
};

PartGraph part_graph(const Topology& topo, const Component& c, std::vector<uint32_t>& local) {
  PartGraph g;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo.component_vertices[c.first_vertex + k];
    local[w] = uint32_t(g.vertices.size());
    g.vertices.push_back(w);
  }
  g.neighbours.resize(g.vertices.size());
  const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
  for (uint32_t t = 0; t + c.cap_triangles < c.triangle_count; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = local[tris[t * 3 + uint32_t(e)]], b = local[tris[t * 3 + uint32_t((e + 1) % 3)]];
      g.neighbours[a].push_back(b);
      g.neighbours[b].push_back(a);
    }
  for (auto& n : g.neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return g;
}

}  // namespace

SmoothSystem::SmoothSystem(const Topology& topo, const Component& c, const std::vector<double>& gamma, double mu)
    : factor_(std::make_unique<Factor>()) {
  std::vector<uint32_t> local(topo.welded_count(), UINT32_MAX);
  const PartGraph g = part_graph(topo, c, local);
  std::vector<int> unknown(g.vertices.size(), -1);  // local id -> unknown index
  for (size_t i = 0; i < g.vertices.size(); ++i)
    if (gamma[g.vertices[i]] > 0) {
      unknown[i] = int(free_.size());
      free_.push_back(g.vertices[i]);
    }
  const int n = int(free_.size());
  neighbour_start_.push_back(0);
  for (size_t i = 0; i < g.vertices.size(); ++i) {
    if (unknown[i] < 0) continue;
    for (uint32_t j : g.neighbours[i]) neighbours_.push_back(g.vertices[j]);
    neighbour_start_.push_back(uint32_t(neighbours_.size()));
  }
  // L_F: a row per part vertex, a column per free vertex.
  std::vector<Eigen::Triplet<double>> lt;
  for (size_t i = 0; i < g.vertices.size(); ++i) {
    const auto& nb = g.neighbours[i];
    if (nb.empty()) continue;
    if (unknown[i] >= 0) lt.emplace_back(int(i), unknown[i], 1.0);
    for (uint32_t j : nb)
      if (unknown[j] >= 0) lt.emplace_back(int(i), unknown[j], -1.0 / double(nb.size()));
  }
  Eigen::SparseMatrix<double> l(int(g.vertices.size()), n);
  l.setFromTriplets(lt.begin(), lt.end());
  Eigen::SparseMatrix<double> k = Eigen::SparseMatrix<double>(l.transpose() * l) * mu;
  for (int i = 0; i < n; ++i) k.coeffRef(i, i) += 1.0 / gamma[free_[size_t(i)]];
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(k);
  if (llt.info() != Eigen::Success)
    throw InternalError("SmoothSystem: the smooth correction's system is not positive definite");
  Eigen::SparseMatrix<double> lower = llt.matrixL();
  lower.makeCompressed();
  Factor& f = *factor_;
  f.col_start.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1);
  f.row.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  f.value.assign(lower.valuePtr(), lower.valuePtr() + lower.nonZeros());
  f.perm.resize(size_t(n));
  for (int i = 0; i < n; ++i) f.perm[size_t(llt.permutationP().indices()[i])] = i;
}

SmoothSystem::~SmoothSystem() = default;
SmoothSystem::SmoothSystem(SmoothSystem&&) noexcept = default;
SmoothSystem& SmoothSystem::operator=(SmoothSystem&&) noexcept = default;

void SmoothSystem::solve(double* x, double* scratch) const {
  const Factor& f = *factor_;
  const size_t n = free_.size();
  for (size_t i = 0; i < n; ++i) scratch[i] = x[f.perm[i]];
  for (size_t j = 0; j < n; ++j) {  // L y = P x, column by column
    const double yj = scratch[j] /= f.value[size_t(f.col_start[j])];
    for (int k = f.col_start[j] + 1; k < f.col_start[j + 1]; ++k) scratch[f.row[size_t(k)]] -= f.value[size_t(k)] * yj;
  }
  for (size_t j = n; j-- > 0;) {  // L^T z = y
    double v = scratch[j];
    for (int k = f.col_start[j] + 1; k < f.col_start[j + 1]; ++k) v -= f.value[size_t(k)] * scratch[f.row[size_t(k)]];
    scratch[j] = v / f.value[size_t(f.col_start[j])];
  }
  for (size_t i = 0; i < n; ++i) x[f.perm[i]] = scratch[i];
}

}  // namespace volskin
