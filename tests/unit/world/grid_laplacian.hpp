#pragma once
// A test matrix with known eigenvalues, for the factorisations' tests.

#include <Eigen/SparseCore>
#include <vector>

namespace granpile {

// The lower triangle of the 5-point Laplacian on an m x m grid plus shift I: eigenvalues
// 4 - 2 cos(k pi / (m + 1)) - 2 cos(l pi / (m + 1)) + shift, the lowest (k = l = 1)
// 4 - 4 cos(pi / (m + 1)) + shift.
inline Eigen::SparseMatrix<double> gridLaplacian(int m, double shift) {
  const Eigen::Index n = Eigen::Index{m} * m;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 + shift);
    if (i % m + 1 < m) t.emplace_back(i + 1, i, -1.0);
    if (i + m < n) t.emplace_back(i + m, i, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

}  // namespace granpile
