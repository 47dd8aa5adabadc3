#pragma once
/// lowerView: CHOLMOD's description, without a copy, of the lower triangle of an n x n symmetric
/// matrix in compressed columns (`columns`: n + 1 starts, `rows` sorted in each column), with its
/// `values`, or of its pattern alone where `values` is null: Eigen's viewAsCholmod of the matrix
/// those arrays hold.

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

namespace granpile {

inline cholmod_sparse lowerView(int n, int* columns, int* rows, double* values) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Eigen::Map<Matrix> matrix(n, n, columns[n], columns, rows, values);
  cholmod_sparse a = Eigen::viewAsCholmod(Eigen::Ref<Matrix>(matrix));
  a.stype = -1;  // the lower triangle
  if (values == nullptr) a.xtype = CHOLMOD_PATTERN;
  return a;
}

}  // namespace granpile
