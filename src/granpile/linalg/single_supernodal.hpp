#pragma once
/// SingleSupernodalFactor: a supernodal LL^T in single precision, on the structure of CHOLMOD's
/// supernodal analysis (its supernodes, their row lists and their places in the factor).
///
/// Left-looking, as CHOLMOD's own double-precision factorisation is: each supernode gathers its
/// columns of A, subtracts the update of every earlier supernode whose rows reach it (SYRK and
/// GEMM into a dense block, scattered through a map of its rows), then factorises its diagonal
/// block (POTRF) and solves for the rows below it (TRSM). In single precision OpenBLAS's kernels
/// run at twice the double rate on the same hardware, and the factor takes half the bytes. Its
/// rounding (about 6e-8 relative) makes it a preconditioner, not a solver, for the stiff matrices
/// of large piles, and its success not a proof of positive definiteness.

#include <cholmod.h>

#include <atomic>
#include <memory>
#include <vector>

namespace granpile {

class SingleSupernodalFactor {
 public:
  /// Factorises the n x n matrix whose lower triangle is given in compressed columns (`columns`,
  /// `rows` sorted in each column, the k-th entry's value values[source[k]]: a principal
  /// submatrix read in place), on the structure `symbolic` found for it (cholmod_analyze,
  /// supernodal, in the matrix's own order; kept by the caller). False where a pivot is not
  /// positive, or where `stop` (may be null) is found set between two supernodes.
  bool factorise(const cholmod_factor& symbolic, const int* columns, const int* rows,
                 const double* values, const int* source, const std::atomic<bool>* stop);
  /// b <- L^-1 b, and b <- L^-T b, for the last factor that succeeded.
  void solveLower(float* b) const;
  void solveUpper(float* b) const;
  /// L(row, column) for the rows of `node`'s supernode: its block, `rowCount` rows by its columns,
  /// in column-major order (CHOLMOD's layout).
  const float* block(std::size_t node) const;
  /// Frees the factor's values.
  void release();

 private:
  const cholmod_factor* symbolic_ = nullptr;
  std::unique_ptr<float[]> x_;  // every supernode's block; not zeroed in bulk: each is per use
  std::size_t size_ = 0;
  std::vector<int> superOf_;  // the supernode of each column
  mutable std::vector<float> work_;
};

}  // namespace granpile
