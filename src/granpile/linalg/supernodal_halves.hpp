#pragma once
/// SupernodalHalves: CHOLMOD's supernodal LL^T of a symmetric matrix, split in two.
///
/// The caller puts each unknown on one of two sides (for a pile: left or right of its axis, so
/// that the halves are mirror images and take the same work). The unknowns of side 0 coupled to
/// side 1 form the separator S; the rest are halves A and B that share no entry. Each half's
/// principal submatrix [A S; S^T H_SS], the separator ordered last, is factorised on its own (on
/// two threads where there are two): its trailing block T_A is the Cholesky factor of
/// H_SS - S_A, S_A = H_SA^T A^-1 H_AS. The dense Schur complement of the separator is then
/// T_A T_A^T + T_B T_B^T - H_SS, and H is positive definite exactly when both halves and it are
/// (Sylvester): a half that fails stops the other one, whose work could no longer give a factor.
/// The same work is done whatever the thread count, so the results are the same.
/// Without sides, or below kSplitUnknowns, the matrix is one half with no separator.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "granpile/linalg/fill_ordering.hpp"

namespace granpile {

class SupernodalHalves {
 public:
  /// Matrices with fewer unknowns are not split: the separator's dense work would not pay.
  static constexpr Eigen::Index kSplitUnknowns = 20000;

  explicit SupernodalHalves(FillOrdering ordering = FillOrdering::MinimumDegree);
  ~SupernodalHalves();
  SupernodalHalves(const SupernodalHalves&) = delete;
  SupernodalHalves& operator=(const SupernodalHalves&) = delete;

  /// The separator, each half's fill-reducing ordering (the whole matrix's, restricted to the
  /// half's interior) and its factor's structure; `sides`
  /// holds 0 or 1 per unknown, or is empty.
  void analyse(const Eigen::SparseMatrix<double>& lower, std::span<const std::int8_t> sides);
  /// Factorises `lower`, whose pattern was analysed; true when it is positive definite. With
  /// `single` the halves' factors are in single precision (single_supernodal.hpp): then true
  /// means positive definite to that precision, and solve() is a preconditioner's.
  bool factorise(const Eigen::SparseMatrix<double>& lower, bool single = false);
  /// x with A x = b for the last positive definite A.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Whether the last factor was in double precision.
  bool exact() const { return !single_; }
  /// The separator's size (0: not split).
  Eigen::Index separatorSize() const { return static_cast<Eigen::Index>(separator_.size()); }

 private:
  struct Half;
  FillOrdering ordering_;
  bool single_ = false;  // the last factorisation's precision
  std::vector<std::unique_ptr<Half>> halves_;
  std::vector<int> separator_;         // global indices, ascending: the Schur complement's order
  std::vector<int> separatorEntries_;  // H_SS's lower entries in `lower`'s values
  std::vector<std::pair<int, int>> separatorPlaces_;  // ... and their (row, column) in it
  Eigen::MatrixXd schur_;  // the Schur complement's Cholesky factor, lower triangle
};

}  // namespace granpile
