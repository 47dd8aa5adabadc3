#pragma once
/// DirectionSolver: Newton's directions and the factorisations behind them (newton_relax.hpp).
///
/// A direction d solves H d = -g to a relative tolerance: by conjugate gradients preconditioned
/// with the last factorisation, made for an earlier H, where few contacts changed since; or by a
/// new factorisation of H + mu M with the smallest shift mu that makes it positive definite,
/// where a grain has lost its contacts or compressed contacts have made H indefinite. Large
/// factors are in single precision and refined to the tolerance (linalg/refined_solve.hpp). The
/// fill-reducing ordering is computed once per pattern (the Hessian's pattern changes only with
/// the neighbour list).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "granpile/linalg/fill_ordering.hpp"
#include "granpile/linalg/sparse_cholesky.hpp"

namespace granpile {

class DirectionSolver {
 public:
  using SparseMatrix = Eigen::SparseMatrix<double>;

  /// `sides`: the factorisation's two halves (PileEnergy::sides); from `singleMinUnknowns`
  /// unknowns on, a factor may be in single precision.
  DirectionSolver(CholeskyKind kind, std::vector<std::int8_t> sides, FillOrdering ordering,
                  long singleMinUnknowns);

  /// True when `a` (lower triangle) is positive definite. With `maySingle`, from
  /// singleMinUnknowns unknowns on, the factor is in single precision: positive definite to
  /// that precision.
  bool factorise(const SparseMatrix& a, long patternId, bool maySingle = false);
  /// Whether `a` is positive definite, for the check of a minimum: where the directions use
  /// single-precision factors, from such a factor (definiteFromFactor); where that fails or
  /// leaves doubt, from a double-precision one, which for large piles holds twice the memory.
  bool isDefinite(const SparseMatrix& a, long patternId);
  /// True when H + mu M is positive definite. It is formed in H's own storage (a copy would hold
  /// the whole matrix once more), and H's diagonal is put back bit for bit after.
  bool factoriseShifted(SparseMatrix& h, const Eigen::VectorXd& mass, double mu, long patternId,
                        bool maySingle = false);
  /// x with A x = b for the last factorised A.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return f_.solve(b); }

  /// A descent direction d with H d = -g to a relative residual `tolerance`: by conjugate
  /// gradients on the last factorisation if `tryCg` and they converge, else by a new
  /// factorisation of H + mu M with the smallest positive definite shift mu in 0, `shiftScale`,
  /// 4 shiftScale, ...
  Eigen::VectorXd direction(SparseMatrix& h, long patternId, const Eigen::VectorXd& g,
                            double tolerance, bool tryCg, const Eigen::VectorXd& mass,
                            double shiftScale);

  long factorisations() const { return factorisations_; }  ///< factorisations done
  long cgIterations() const { return cgIterations_; }      ///< CG iterations done
  /// Whether the last direction tried conjugate gradients and they failed.
  bool cgFailed() const { return cgFailed_; }

 private:
  // d with (H + mu M) d = -g, and true, where H + mu M is positive definite.
  bool directionAt(SparseMatrix& h, const Eigen::VectorXd& mass, double mu, long patternId,
                   const Eigen::VectorXd& g, double tolerance, Eigen::VectorXd& d);
  // The shifts' search: mu from a quarter of the last one, and the bookkeeping after it.
  Eigen::VectorXd directionByFactorisation(SparseMatrix& h, long patternId,
                                           const Eigen::VectorXd& g, double tolerance,
                                           const Eigen::VectorXd& mass, double shiftScale);

  SparseCholesky f_;
  std::vector<std::int8_t> sides_;
  long singleMinUnknowns_;
  long pattern_ = -1;
  bool valid_ = false;
  long factorisations_ = 0;
  long cgIterations_ = 0;
  bool cgFailed_ = false;
  double lastShift_ = 0.0;  // the shift of the last direction by factorisation
  long skipLower_ = 0;      // directions left that start at lastShift_, not a quarter of it
  long skipBackoff_ = 0;    // how many the last failure of a quarter set
};

}  // namespace granpile
