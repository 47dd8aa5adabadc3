// relax.method = "newton": the static state as a minimum of the potential energy.
//
// Each iteration is a semismooth Newton step: the direction solves H d = -grad Pi with the exact
// sparse Hessian H of the current contacts (pile_energy.hpp), whose set changes as contacts open
// and close. A contact that the step closes or opens is only seen by the next iteration, so the
// energy may rise for a step or two while the contact set settles: a step is taken whole when Pi
// ends below the highest of the last few energies (the non-monotone rule of Grippo, Lampariello
// and Lucidi, SIAM J. Numer. Anal. 23, 707 (1986)), and otherwise halved until Pi drops. A trust
// region of one Verlet skin keeps any grain from jumping through a neighbour.
//
// The linear solves reuse work near the solution, where H changes by the few contacts that opened
// or closed: the last sparse Cholesky factorisation (sparse_cholesky.hpp: simplicial LDL^T or
// supernodal LL^T) preconditions conjugate gradients on the new H, where at most a dozen contacts
// (fewer after an attempt failed) changed since it, to a tolerance that tightens with the residual
// down to what the target needs (an inexact Newton method). Earlier, or when they fail to converge
// within a few iterations, H is factorised anew, with the smallest shift mu M (M the masses) that
// makes it positive definite where a grain has lost its contacts or compressed contacts have made
// it indefinite.
//
// Near the end, a step that changed a few contacts is followed by steps of the grains near them
// alone, the rest of the pile held (local_relax.hpp): the last contacts to open often do so one
// after another, a few per whole-pile step.
//
// A pile that is its own mirror image (mirror_symmetry.hpp: the paper's piles) stays symmetric
// under these steps, so they are solved on the symmetric block of H alone, half the unknowns.
//
// The first step may hold pairs closed that are open (HeldPairs, pile_energy.hpp): from the
// untouched lattice the touching ones, from an estimate the ones it expects closed where its own
// Hessian is not positive definite (scenario/coarse_start.hpp).
//
// At the end H itself must factorise as positive definite (Sylvester's inertia: a true
// minimum; not checked for the smaller piles below L/2 of a coarse start, RelaxSettings), or, at a
// symmetric state, both its symmetric and its antisymmetric block. Otherwise the state is a saddle
// (or a minimum among the symmetric states alone), the iteration goes on with the whole H, and:
// inverse iteration on (H + sigma M)^-1 M finds the direction of most negative curvature, a line
// search along it lowers Pi, and the minimisation starts again. Where no step along it lowers Pi
// the run ends, static but not verified.

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>

#include "granpile/world/local_relax.hpp"
#include "granpile/world/mirror_symmetry.hpp"
#include "granpile/world/pile_energy.hpp"
#include "granpile/world/refined_solve.hpp"
#include "granpile/world/simulation.hpp"
#include "granpile/world/sparse_cholesky.hpp"

namespace granpile {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

constexpr int kMaxCgIterations = 6;                // beyond this, factorise H anew
constexpr int kMaxRefinements = 20;                // on a single-precision factor
constexpr double kCertificateTolerance = 1e-8;     // its check of a minimum converges to this
constexpr int kMaxCertificateIterations = 30;      // within these
constexpr double kCgResidual = 1e-2;               // conjugate gradients are tried below this,
constexpr long kMaxChangedForCg = 12;              // after at most this many contact changes
constexpr double kShiftGrow = 4.0;                 // mu while H + mu M is not positive definite
constexpr long kMaxShiftSkips = 4;                 // directions that keep the last shift at most
constexpr int kEnergyMemory = 5;                   // the non-monotone rule's reference energies
constexpr double kSufficientDecrease = 1e-4;       // Armijo's constant
constexpr int kMaxHalvings = 50;                   // a step shorter than 2^-50 of Newton's: give up
constexpr double kNearlyLinear = 0.9;              // a whole step's fall over its slope: longer
constexpr double kMaxExtension = 8.0;              // steps, up to this many Newton steps
constexpr int kInverseIterations = 40;             // for the negative-curvature direction
constexpr int kMaxEscapes = 20;                    // saddles left before the run gives up
constexpr double kEscapeShiftStep = 16.0;          // the search for the escape's shift
constexpr double kWarmStartResidual = 1e-3;        // the linear warm start stops here
constexpr double kTouchingGap = 1e-6;              // gaps below this fraction of the skin: touching
constexpr double kMirrorTolerance = 1e-9;          // images this close, in skins, are made exact
constexpr long kNestedDissectionUnknowns = 60000;  // the half pile's block ordered by METIS
constexpr double kLocalResidual = 0.1;             // below this, a step that changed at most
constexpr long kMaxChangedForLocal = 64;           // this many contacts is followed by local
constexpr double kLocalRadius = 6.0;               // steps of the grains this many diameters
constexpr int kMaxLocalIterations = 20;            // from them (local_relax.hpp), at most these
constexpr double kLocalTolerance = 1e-2;           // to this fraction of the step's residual

// Eigen's preconditioner interface around a factorisation made for an earlier Hessian.
class EarlierFactorisation {
 public:
  void use(const SparseCholesky& f) { f_ = &f; }
  template <class Matrix>
  EarlierFactorisation& analyzePattern(const Matrix&) {
    return *this;
  }
  template <class Matrix>
  EarlierFactorisation& factorize(const Matrix&) {
    return *this;
  }
  template <class Matrix>
  EarlierFactorisation& compute(const Matrix&) {
    return *this;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return f_->solve(b); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const SparseCholesky* f_ = nullptr;
};

// Newton directions and the factorisations behind them; the fill-reducing ordering is computed
// once per pattern (the Hessian's pattern changes only with the neighbour list).
class DirectionSolver {
 public:
  DirectionSolver(CholeskyKind kind, std::vector<std::int8_t> sides, FillOrdering ordering,
                  long singleMinUnknowns)
      : f_(kind, ordering), sides_(std::move(sides)), singleMinUnknowns_(singleMinUnknowns) {}
  // True when `a` is positive definite. With `maySingle`, from singleMinUnknowns_ unknowns on,
  // the factor is in single precision (SparseCholesky): positive definite to that precision.
  bool factorise(const SparseMatrix& a, long patternId, bool maySingle = false) {
    if (patternId != pattern_) {
      f_.analyse(a, sides_);
      pattern_ = patternId;
    }
    ++factorisations_;
    valid_ = f_.factorise(a, maySingle && a.rows() >= singleMinUnknowns_);
    return valid_;
  }
  // Whether `a` is positive definite, for the check of a minimum: where the directions use
  // single-precision factors, from such a factor (definiteFromFactor, refined_solve.hpp); where it
  // fails or leaves doubt, from a double-precision one. At L = 3000 CHOLMOD's double factor
  // held 1.75 GB.
  bool isDefinite(const SparseMatrix& a, long patternId) {
    const bool definite = factorise(a, patternId, true);
    if (f_.exact()) return definite;
    if (definite) {
      const std::optional<bool> answer = definiteFromFactor(
          a, f_, kCertificateTolerance, kMaxCertificateIterations, cgIterations_);
      if (answer) return *answer;
    }
    return factorise(a, patternId);
  }
  // True when H + mu M is positive definite. It is formed in H's own storage (a copy held 270 MB
  // more at L = 3000), and H's diagonal is put back bit for bit after.
  bool factoriseShifted(SparseMatrix& h, const Eigen::VectorXd& mass, double mu, long patternId,
                        bool maySingle = false) {
    if (mu == 0.0) return factorise(h, patternId, maySingle);
    const Eigen::VectorXd diagonal = h.diagonal();  // the pattern holds the whole diagonal
    h.diagonal() += mu * mass;
    const bool definite = factorise(h, patternId, maySingle);
    h.diagonal() = diagonal;
    return definite;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return f_.solve(b); }

  // A descent direction d with H d = -g to a relative residual `tolerance`: by conjugate
  // gradients on the last factorisation if `tryCg` and they converge, else by a new
  // factorisation of H + mu M with the smallest positive definite shift mu in 0, `shiftScale`,
  // 4 shiftScale, ...
  Eigen::VectorXd direction(SparseMatrix& h, long patternId, const Eigen::VectorXd& g,
                            double tolerance, bool tryCg, const Eigen::VectorXd& mass,
                            double shiftScale) {
    if (valid_ && tryCg) {
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower, EarlierFactorisation> cg;
      cg.preconditioner().use(f_);
      cg.setMaxIterations(kMaxCgIterations);
      cg.setTolerance(tolerance);
      cg.compute(h);
      Eigen::VectorXd d = cg.solve(-g);
      cgIterations_ += cg.iterations();
      cgFailed_ = cg.info() != Eigen::Success || d.dot(g) >= 0.0;
      if (!cgFailed_) return d;
    } else {
      cgFailed_ = false;
    }
    // From a quarter of the last shift needed, not from zero. Where H stays indefinite over many
    // iterations (a pile near a saddle) a quarter keeps failing, costing a second factorisation
    // each time: after a failure the next 1, 2, then 4 directions start at the last shift (not
    // more, so that a shift no longer needed does not slow the end for long).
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
  long factorisations() const { return factorisations_; }
  long cgIterations() const { return cgIterations_; }
  /// Whether the last direction tried conjugate gradients and they failed.
  bool cgFailed() const { return cgFailed_; }

 private:
  // d with (H + mu M) d = -g, and true, where H + mu M is positive definite: from its
  // single-precision factor refined by conjugate gradients to `tolerance`, or where that factor
  // does not reach it, from a double-precision one.
  bool directionAt(SparseMatrix& h, const Eigen::VectorXd& mass, double mu, long patternId,
                   const Eigen::VectorXd& g, double tolerance, Eigen::VectorXd& d) {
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

  SparseCholesky f_;
  std::vector<std::int8_t> sides_;
  long singleMinUnknowns_;  // RelaxSettings::newtonSingleMinUnknowns  // the factorisation's two
                            // halves (PileEnergy::sides)
  long pattern_ = -1;
  bool valid_ = false;
  long factorisations_ = 0;
  long cgIterations_ = 0;
  bool cgFailed_ = false;
  double lastShift_ = 0.0;  // the shift of the last direction by factorisation
  long skipLower_ = 0;      // directions left that start at lastShift_, not a quarter of it
  long skipBackoff_ = 0;    // how many the last failure of a quarter set
};

}  // namespace

RelaxResult Simulation::relaxByNewton(const CheckCallback& onCheck) {
  ParticleStore& p = world_.particles;
  // A pile that is its own mirror image is solved in its symmetric displacements while its
  // state stays symmetric (mirror_symmetry.hpp): its images are first made exact.
  std::optional<MirrorSymmetry> mirror;
  if (settings_.newtonMirror) mirror = MirrorSymmetry::find(p, kMirrorTolerance * settings_.skin);
  if (mirror) mirror->symmetrise(p);
  const PileEnergy exact(p, world_.law, world_.gravity);
  const Eigen::VectorXd& mass = exact.masses();
  // The shift's scale: a contact's k/m, (pi/(50 dt))^2 for the derived dt, a hundredth of it.
  const double baseShift = 1e-2 / (settings_.dt * settings_.dt);
  // The stiffness dt was derived for, k = (m/2)(pi/t_c)^2 with t_c = 50 dt.
  const double contactTime = 50.0 * settings_.dt;
  const double touching = 0.5 * mass.maxCoeff() * std::pow(std::numbers::pi / contactTime, 2);
  // A nonlinear law's stiffness vanishes at zero overlap, so Newton from the untouched lattice
  // overshoots contact after contact. The linear law with that stiffness first finds nearly the
  // right contact set and displacements; the true law then starts from there.
  // (Built only then: at L = 3000 each PileEnergy holds 90 MB.)
  const bool nonlinearLaw = !std::holds_alternative<LinearLaw>(world_.law);
  std::optional<PileEnergy> linear;
  if (settings_.newtonFromLattice && nonlinearLaw) {
    linear.emplace(p, LinearLaw({touching, 0.0}), world_.gravity);
  }
  const PileEnergy* energy = linear ? &*linear : &exact;
  const auto residualOf = [&](const Eigen::VectorXd& g) {
    double worst = 0.0;
    for (Eigen::Index k = 0; k < g.size(); k += 2) {
      worst = std::max(worst, std::hypot(g[k], g[k + 1]) / (mass[k] * world_.gravity));
    }
    return worst;
  };
  const auto moveTo = [&](const Eigen::VectorXd& x) {
    energy->place(x, p);
    neighbors_.update(p);
  };

  RelaxResult result;
  // The linear algebra's space: the symmetric coordinates y (u = P y) while `symmetric` is set,
  // with the block P^T H P and the masses P^T M P, or all the unknowns.
  std::optional<MirrorBasis> symmetric;
  if (mirror) symmetric.emplace(*mirror, Parity::Symmetric);
  // AMD orders the half pile's block badly from a few ten thousand unknowns on: at L = 1000 its
  // order takes 2.5 times METIS's work, at L = 400 1.8 times, which there costs less than METIS's
  // own time (fill_ordering.hpp).
  const auto orderingOf = [&](const std::optional<MirrorBasis>& half) {
    return half && settings_.cholesky == CholeskyKind::Supernodal &&
                   half->size() >= kNestedDissectionUnknowns
               ? FillOrdering::NestedDissection
               : FillOrdering::MinimumDegree;
  };
  auto solver = std::make_unique<DirectionSolver>(
      settings_.cholesky, symmetric ? symmetric->sides() : exact.sides(), orderingOf(symmetric),
      settings_.newtonSingleMinUnknowns);
  long retiredFactorisations = 0;  // of the solvers before `solver`
  long retiredCgIterations = 0;
  const auto factorisations = [&] { return retiredFactorisations + solver->factorisations(); };
  const Eigen::VectorXd reducedMass =
      symmetric ? symmetric->reduceDiagonal(mass) : Eigen::VectorXd();
  // H, or while `symmetric` is set its block P^T H P, written straight from the pairs.
  HessianPattern h;
  long hPattern = -1;  // the neighbour-list build h was made for
  const auto assemble = [&](const Eigen::VectorXd& x, const HeldPairs& held) {
    if (hPattern != neighbors_.builds()) {
      h = HessianPattern{};  // the old pattern is freed before the new one is built
      h = symmetric ? energy->hessianPattern(neighbors_.pairs(), *symmetric)
                    : energy->hessianPattern(neighbors_.pairs());
      hPattern = neighbors_.builds();
    }
    energy->hessian(x, neighbors_.pairs(), h, held);
  };
  const auto systemMass = [&]() -> const Eigen::VectorXd& {
    return symmetric ? reducedMass : mass;
  };
  // At a symmetric state H is positive definite exactly when its symmetric and antisymmetric
  // blocks are. Where one is not, the state is a saddle (or a minimum among the symmetric states
  // alone), and the iteration goes on with the whole H.
  const auto atMinimum = [&](const Eigen::VectorXd& x) {
    if (symmetric && solver->isDefinite(h.lower, hPattern)) {
      // The antisymmetric block has the symmetric one's pattern (each grain off the axis has
      // both coordinates in either, each on it one), so it takes its place and its analysis:
      // a second pattern and its work arrays raised the L = 3000 peak from 3.59 to 4.34 GiB.
      energy->placeBlocks(neighbors_.pairs(), MirrorBasis(*mirror, Parity::Antisymmetric), h);
      energy->hessian(x, neighbors_.pairs(), h);
      if (solver->isDefinite(h.lower, hPattern)) return true;
    }
    if (symmetric) {
      symmetric.reset();
      retiredFactorisations += solver->factorisations();
      retiredCgIterations += solver->cgIterations();
      solver = std::make_unique<DirectionSolver>(settings_.cholesky, exact.sides(),
                                                 orderingOf(symmetric),
                                                 settings_.newtonSingleMinUnknowns);
      hPattern = -1;  // the whole H from here on
      assemble(x, {});
    }
    return solver->isDefinite(h.lower, hPattern);
  };

  // The pairs the first step holds closed: from the untouched lattice the touching ones, from
  // an estimate those it expects closed (RelaxSettings::newtonClosedAtStart).
  const auto pairsToHold = [&](const Eigen::VectorXd& x) {
    if (settings_.newtonFromLattice) {
      return energy->pairsCloserThan(x, neighbors_.pairs(), kTouchingGap * settings_.skin);
    }
    // Both in the order of (i, j), the list's own: one pass over each.
    std::vector<IndexPair>& expected = settings_.newtonClosedAtStart;
    const auto before = [](IndexPair a, IndexPair b) {
      return a.i < b.i || (a.i == b.i && a.j < b.j);
    };
    std::sort(expected.begin(), expected.end(), before);
    const std::span<const IndexPair> pairs = neighbors_.pairs();
    std::vector<char> held(pairs.size(), 0);
    auto next = expected.begin();
    for (std::size_t k = 0; k < held.size(); ++k) {
      while (next != expected.end() && before(*next, pairs[k])) ++next;
      held[k] = next != expected.end() && !before(pairs[k], *next) ? 1 : 0;
    }
    return held;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(exact.dofs());  // displacements
  // Conjugate gradients on the last factorisation need more iterations the more contacts opened
  // or closed since it: in piles of L = 150 to 800 they converged within kMaxCgIterations in 104
  // of 105 attempts after at most 12 changes, 9 of 21 after 14 to 34 and none of 4 after more. A
  // failed attempt costs about a factorisation at L = 1000, so beyond kMaxChangedForCg changes
  // it is skipped (docs/performance.md).
  Eigen::VectorXd xFactorised;  // where the last factorisation was made, for the pairs of
  long patternFactorised = -1;  // this neighbour-list build
  long factorisationsSeen = 0;
  const auto noteFactorisation = [&] {
    if (factorisations() == factorisationsSeen) return;
    factorisationsSeen = factorisations();
    xFactorised = x;
    patternFactorised = hPattern;
  };
  // An attempt that fails lowers the limit below its count for the rest of the run: at L = 3000
  // five attempts after 12 changes each failed in the last iterations, 1.8 s apiece.
  long maxChangedForCg = kMaxChangedForCg;
  long changedForCg = 0;  // the count the last attempt was made after
  // The pairs closed at this iteration's x, found once for both the CG test and the local steps
  // (a pass over the pairs: about 70 ms at L = 3000); emptied where x moves.
  std::vector<char> closedAtX;
  const auto closedAt = [&]() -> const std::vector<char>& {
    if (closedAtX.empty()) closedAtX = energy->pairsCloserThan(x, neighbors_.pairs(), 0.0);
    return closedAtX;
  };
  const auto fewContactsChanged = [&] {
    changedForCg = 0;
    if (patternFactorised != hPattern) return true;  // other pairs: no count
    const std::vector<char> before = energy->pairsCloserThan(xFactorised, neighbors_.pairs(), 0.0);
    const std::vector<char>& now = closedAt();
    long changed = 0;
    for (std::size_t k = 0; k < now.size(); ++k) changed += before[k] != now[k] ? 1 : 0;
    changedForCg = changed;
    return changed <= maxChangedForCg;
  };
  // After a step from a residual below kLocalResidual that changed a few contacts, the grains
  // near them take steps of their own (local_relax.hpp): a crack that opens a few contacts per
  // whole-pile step runs to its end there. Only in large piles (RelaxSettings::
  // newtonLocalMinGrains): in smaller ones a whole-pile step costs little more.
  const double diameter = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  const Eigen::VectorXd pairWeight =  // P^T P, to project a displacement onto the symmetric ones
      symmetric ? symmetric->reduceDiagonal(Eigen::VectorXd::Ones(exact.dofs()))
                : Eigen::VectorXd();
  double pi = 0.0;
  std::deque<double> recent;  // the last accepted energies
  const auto relaxNearChanges = [&](const std::vector<char>& closedBefore, double residual) {
    const std::vector<char> closedNow = energy->pairsCloserThan(x, neighbors_.pairs(), 0.0);
    std::vector<std::size_t> changed;
    for (std::size_t k = 0; k < closedNow.size(); ++k) {
      if (closedNow[k] != closedBefore[k]) changed.push_back(k);
    }
    if (changed.empty() || static_cast<long>(changed.size()) > kMaxChangedForLocal) return;
    const LocalRelaxSettings local{kLocalRadius * diameter,
                                   world_.gravity,
                                   std::max(kLocalTolerance * residual, 0.1 * settings_.residual),
                                   kMaxLocalIterations,
                                   settings_.skin,
                                   1e-6 * baseShift};
    const LocalRelaxResult r =
        relaxAround(*energy, neighbors_.pairs(), changed, p.position, local, x);
    if (r.iterations == 0) return;
    // The region's steps keep a symmetric state symmetric only to round-off.
    if (symmetric) x = symmetric->expand(symmetric->reduce(x).cwiseQuotient(pairWeight));
    moveTo(x);
    pi = energy->energy(x, neighbors_.pairs());
    recent.back() = pi;
    result.localIterations += r.iterations;
  };
  neighbors_.update(p);
  pi = energy->energy(x, neighbors_.pairs());
  recent.assign(1, pi);
  // The state check recomputes the forces from the absolute positions X + u, whose grid of
  // about 1e-17 m limits that residual to a few 1e-9 of a weight; the iteration's own residual
  // (displacement form, pile_energy.hpp) is the one that converged, and the check reports it.
  const auto finish = [&](RelaxEnding ending) {
    result.ending = ending;
    result.last = check();
    result.residualFromPositions = result.last.maxResidual;
    result.last.maxResidual = result.newtonResiduals.back();
    result.factorisations = factorisations();
    result.cgIterations = retiredCgIterations + solver->cgIterations();
    result.mirrorSymmetric = symmetric.has_value();
    return result;
  };
  while (true) {
    closedAtX.clear();  // x moved, or its pairs did
    const Eigen::VectorXd g = energy->gradient(x, neighbors_.pairs());
    const double residual = residualOf(g);
    result.newtonResiduals.push_back(residual);
    if (energy != &exact && residual < kWarmStartResidual) {
      energy = &exact;
      pi = energy->energy(x, neighbors_.pairs());
      recent.assign(1, pi);
      continue;
    }
    // The hook (progress, checkpoints, a stop request) gets the iteration's own residual, not a
    // full check(): its forces and contact measures took 3 % of an L = 100 run.
    if (onCheck) {
      StateCheck progress;
      progress.step = step_;
      progress.time = time();
      progress.rampDone = true;
      progress.maxResidual = residual;
      if (!onCheck(progress)) return finish(RelaxEnding::Stopped);
    }
    // The first step holds the contacts the start expects closed (pairsToHold) with the
    // stiffness dt was derived for, k = (m/2)(pi/(50 dt))^2: from the untouched lattice it is
    // then the elastic lattice's response to gravity instead of a blind step. An estimate is held
    // only where its own contacts leave H indefinite: then it has opened regions that must close
    // (at L = 1000, thousands of contacts: docs/performance.md), and otherwise the held pairs it
    // predicts wrongly (about 1 %) would only cost an iteration.
    bool holding = result.newtonResiduals.size() == 1 && residual >= settings_.residual &&
                   (settings_.newtonFromLattice || !settings_.newtonClosedAtStart.empty());
    bool factorisedExact = false;  // H's factorisation is current: CG on it converges at once
    assemble(x, {});
    if (holding && !settings_.newtonFromLattice) {
      factorisedExact = solver->factorise(h.lower, hPattern, true);
      noteFactorisation();
      holding = !factorisedExact;
    }
    result.heldAtStart = result.heldAtStart || holding;
    const std::vector<char> heldMask = holding ? pairsToHold(x) : std::vector<char>{};
    std::vector<IndexPair>().swap(settings_.newtonClosedAtStart);  // 34 MB at L = 3000
    const HeldPairs held{heldMask, touching};
    if (holding) assemble(x, held);
    if (residual < settings_.residual) {
      if (!settings_.newtonVerifyMinimum) return finish(RelaxEnding::Static);
      if (atMinimum(x)) {
        result.minimumVerified = true;
        return finish(RelaxEnding::Static);
      }
      if (result.negativeCurvatureEscapes >= kMaxEscapes) return finish(RelaxEnding::StepLimit);
      // A saddle: the most negative curvature direction of M^-1 H, by inverse iteration with a
      // shift that makes H + sigma M positive definite.
      // sigma within a factor 2 above -lambda_min, so that the iteration converges fast: steps
      // of 16 from 1e-12 of the shift's scale, then two bisections of the last step (doubling
      // from there had taken about 20 factorisations of the whole H per escape).
      double sigma = 1e-12 * baseShift;
      double tooLow = 0.0;  // the largest shift found not to suffice
      while (!solver->factoriseShifted(h.lower, mass, sigma, hPattern)) {
        tooLow = sigma;
        sigma *= kEscapeShiftStep;
      }
      bool factorised = true;  // the last factorisation is H + sigma M's
      for (int k = 0; k < 2 && tooLow > 0.0; ++k) {
        const double middle = std::sqrt(tooLow * sigma);
        factorised = solver->factoriseShifted(h.lower, mass, middle, hPattern);
        if (factorised) {
          sigma = middle;
        } else {
          tooLow = middle;
        }
      }
      if (!factorised) solver->factoriseShifted(h.lower, mass, sigma, hPattern);
      noteFactorisation();
      Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(x.size(), 1.0, 2.0);
      for (int k = 0; k < kInverseIterations; ++k) {
        v = solver->solve(mass.cwiseProduct(v));
        v /= v.cwiseAbs().maxCoeff();
      }
      // Step along +-v, doubling from a thousandth of the skin until Pi drops.
      bool escaped = false;
      for (double t = 1e-3 * settings_.skin; t <= settings_.skin && !escaped; t *= 2.0) {
        for (const double sign : {1.0, -1.0}) {
          const Eigen::VectorXd trialX = x + sign * t * v;
          moveTo(trialX);
          const double trial = energy->energy(trialX, neighbors_.pairs());
          if (trial < pi) {
            x = trialX;
            pi = trial;
            escaped = true;
            break;
          }
        }
      }
      ++result.negativeCurvatureEscapes;
      if (!escaped) {
        // The same state would give the same direction again. Contacts at zero overlap that close
        // along it can hold such a state (a minimum of Pi, though not of the closed contacts'
        // energy): which one it is, the inertia of H does not tell.
        moveTo(x);
        result.reason =
            "the Newton iteration is static, but its Hessian is not positive definite and no step "
            "along the most negative curvature lowers the energy: not a verified minimum";
        return finish(RelaxEnding::Aborted);
      }
      recent.assign(1, pi);
      continue;
    }
    if (step_ >= settings_.maxSteps) return finish(RelaxEnding::StepLimit);
    ++step_;
    // Inexact Newton: the linear solve's tolerance tightens with the residual, so that the
    // convergence stays quadratic, but no further than the target needs: the new gradient is the
    // linear system's residual to first order, so a tenth of target / residual already lands
    // below the target (the Hertz piles save the last step's factorisation or conjugate
    // gradients, and L = 3000 no longer stalls near 1e-5: docs/performance.md). While contacts
    // still open and close by the hundred, the last factorisation is too far from H for
    // conjugate gradients (at L = 400 they failed in every iteration above a residual of 1e-2):
    // those iterations factorise at once.
    const double tolerance =
        std::min(1e-2, std::max(1e-2 * residual, 0.1 * settings_.residual / residual));
    Eigen::VectorXd heldGradient;
    if (holding) heldGradient = energy->gradient(x, neighbors_.pairs(), held);
    const Eigen::VectorXd& stepGradient = holding ? heldGradient : g;
    const Eigen::VectorXd systemStep = solver->direction(
        h.lower, hPattern, symmetric ? symmetric->reduce(stepGradient) : stepGradient, tolerance,
        factorisedExact || (residual < kCgResidual && fewContactsChanged()), systemMass(),
        1e-6 * baseShift);
    const Eigen::VectorXd d = symmetric ? symmetric->expand(systemStep) : systemStep;
    if (solver->cgFailed() && !factorisedExact && changedForCg > 0) {
      maxChangedForCg = changedForCg - 1;
    }
    noteFactorisation();
    const double slope = g.dot(d);
    const double reference = *std::max_element(recent.begin(), recent.end());
    double t = std::min(1.0, settings_.skin / d.cwiseAbs().maxCoeff());
    const bool mayGoLocal =
        !holding && residual < kLocalResidual && exact.dofs() >= 2 * settings_.newtonLocalMinGrains;
    const long buildBefore = neighbors_.builds();
    const std::vector<char> closedBefore = mayGoLocal ? closedAt() : std::vector<char>{};
    bool accepted = false;
    bool tookWhole = false;  // the first trial, t = whole, was accepted
    const double before = pi;
    const double whole = t;
    for (int halvings = 0; halvings <= kMaxHalvings && !accepted; ++halvings, t *= 0.5) {
      const Eigen::VectorXd trialX = x + t * d;
      moveTo(trialX);
      const double trial = energy->energy(trialX, neighbors_.pairs());
      // Near the solution the energy change is below its round-off: the full step is then taken.
      const bool flat = std::abs(trial - pi) <= 1e-10 * std::abs(pi);
      const double bound = (halvings == 0 ? reference : pi) + kSufficientDecrease * t * slope;
      if (trial <= bound || (halvings == 0 && flat)) {
        x = trialX;
        pi = trial;
        accepted = true;
        tookWhole = halvings == 0;
      }
    }
    // A whole step whose energy fell nearly as much as its slope predicts (along a quadratic it
    // falls by half that): under a nonlinear law the energy is then nearly linear along it, as
    // where Hertz contacts soften while they open (E ~ overlap^(5/2): Newton takes such an
    // overlap only to a third), so longer steps are tried while they lower it, within the trust
    // region. L = 3000 Hertz took 52 iterations instead of 140. (Under the linear law the same
    // steps took L = 3000 from 55 iterations to 77: there the energy bends only where contacts
    // open or close within the step.)
    if (nonlinearLaw && tookWhole && pi - before <= kNearlyLinear * whole * slope) {
      const double longest = std::min(kMaxExtension, settings_.skin / d.cwiseAbs().maxCoeff());
      for (double reached = whole, longer = 2.0 * whole; longer <= longest; longer *= 2.0) {
        const Eigen::VectorXd farX = x + (longer - reached) * d;
        moveTo(farX);
        const double far = energy->energy(farX, neighbors_.pairs());
        if (!(far < pi)) {
          moveTo(x);
          break;
        }
        x = farX;
        pi = far;
        reached = longer;
      }
    }
    if (!accepted && holding) {
      moveTo(x);  // the held contacts misled the step: the next one is Newton's own
      continue;
    }
    if (!accepted) {
      moveTo(x);
      result.reason = "the Newton iteration found no step that lowers the energy";
      return finish(RelaxEnding::Aborted);
    }
    recent.push_back(pi);
    if (recent.size() > kEnergyMemory) recent.pop_front();
    if (mayGoLocal && neighbors_.builds() == buildBefore) relaxNearChanges(closedBefore, residual);
  }
}

}  // namespace granpile
