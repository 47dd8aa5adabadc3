#include "granpile/relax/newton_direction.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "granpile/linalg/refined_solve.hpp"

namespace granpile {
namespace {

constexpr int kMaxCgIterations = 6;             // beyond this, factorise H anew
constexpr int kMaxRefinements = 20;             // on a single-precision factor
constexpr double kCertificateTolerance = 1e-8;  // its check of a minimum converges to this
constexpr int kMaxCertificateIterations = 30;   // within these
constexpr double kShiftGrow = 4.0;              // mu while H + mu M is not positive definite
constexpr long kMaxShiftSkips = 4;              // directions that keep the last shift at most

}  // namespace

DirectionSolver::DirectionSolver(CholeskyKind kind, std::vector<std::int8_t> sides,
                                 FillOrdering ordering, long singleMinUnknowns)
    : f_(kind, ordering), sides_(std::move(sides)), singleMinUnknowns_(singleMinUnknowns) {}

bool DirectionSolver::factorise(const SparseMatrix& a, long patternId, bool maySingle) {
  if (patternId != pattern_) {
    f_.analyse(a, sides_);
    pattern_ = patternId;
  }
  ++factorisations_;
  valid_ = f_.factorise(a, maySingle && a.rows() >= singleMinUnknowns_);
  return valid_;
}

bool DirectionSolver::isDefinite(const SparseMatrix& a, long patternId) {
  const bool definite = factorise(a, patternId, true);
  if (f_.exact()) return definite;
  if (definite) {
    const std::optional<bool> answer =
        definiteFromFactor(a, f_, kCertificateTolerance, kMaxCertificateIterations, cgIterations_);
    if (answer) return *answer;
  }
  return factorise(a, patternId);
}

bool DirectionSolver::factoriseShifted(SparseMatrix& h, const Eigen::VectorXd& mass, double mu,
                                       long patternId, bool maySingle) {
  if (mu == 0.0) return factorise(h, patternId, maySingle);
  const Eigen::VectorXd diagonal = h.diagonal();  // the pattern holds the whole diagonal
  h.diagonal() += mu * mass;
  const bool definite = factorise(h, patternId, maySingle);
  h.diagonal() = diagonal;
  return definite;
}

Eigen::VectorXd DirectionSolver::direction(SparseMatrix& h, long patternId,
                                           const Eigen::VectorXd& g, double tolerance, bool tryCg,
                                           const Eigen::VectorXd& mass, double shiftScale) {
  if (valid_ && tryCg) {
    const Refined r = refine(h, Eigen::VectorXd(), f_, -g, tolerance, kMaxCgIterations);
    cgIterations_ += r.iterations;
    cgFailed_ = !r.converged || r.indefinite || r.x.dot(g) >= 0.0;
    if (!cgFailed_) return r.x;
  } else {
    cgFailed_ = false;
  }
  return directionByFactorisation(h, patternId, g, tolerance, mass, shiftScale);
}

// From a quarter of the last shift needed, not from zero. Where H stays indefinite over many
// iterations (a pile near a saddle) a quarter keeps failing, costing a second factorisation each
// time: after a failure the next 1, 2, then 4 directions start at the last shift (not more, so
// that a shift no longer needed does not slow the end for long).
Eigen::VectorXd DirectionSolver::directionByFactorisation(SparseMatrix& h, long patternId,
                                                          const Eigen::VectorXd& g,
                                                          double tolerance,
                                                          const Eigen::VectorXd& mass,
                                                          double shiftScale) {
  const double lower = lastShift_ / kShiftGrow;
  const bool tryLower = skipLower_ == 0;
  double mu = !tryLower ? lastShift_ : lower < shiftScale ? 0.0 : lower;
  const double first = mu;
  Eigen::VectorXd d;
  while (!directionAt(h, mass, mu, patternId, g, tolerance, d)) {
    mu = mu == 0.0 ? shiftScale : mu * kShiftGrow;
  }
  if (!tryLower) {
    --skipLower_;
  } else if (mu > first) {
    skipBackoff_ = std::clamp(2 * skipBackoff_, 1L, kMaxShiftSkips);
    skipLower_ = skipBackoff_;
  } else {
    skipBackoff_ = 0;
  }
  lastShift_ = mu;
  return d;
}

// From the single-precision factor refined by conjugate gradients to `tolerance`, or where that
// factor does not reach it, from a double-precision one.
bool DirectionSolver::directionAt(SparseMatrix& h, const Eigen::VectorXd& mass, double mu,
                                  long patternId, const Eigen::VectorXd& g, double tolerance,
                                  Eigen::VectorXd& d) {
  if (!factoriseShifted(h, mass, mu, patternId, true)) return false;
  if (!f_.exact()) {
    const Refined r = refine(h, mu * mass, f_, -g, tolerance, kMaxRefinements);
    cgIterations_ += r.iterations;
    if (r.indefinite) return false;
    if (r.converged && r.x.dot(g) < 0.0) {
      d = r.x;
      return true;
    }
    if (!factoriseShifted(h, mass, mu, patternId)) return false;
  }
  d = -solve(g);
  return true;
}

}  // namespace granpile
