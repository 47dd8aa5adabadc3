#pragma once
/// NewtonRelaxer (relax.method = "newton"): the static state as a minimum of the potential energy.
///
/// Each iteration is a semismooth Newton step: the direction solves H d = -grad Pi with the exact
/// sparse Hessian H of the current contacts (energy/pile_energy.hpp), whose set changes as
/// contacts open and close. A contact that the step closes or opens is only seen by the next
/// iteration, so the energy may rise for a step or two while the contact set settles: a step is
/// taken whole when Pi ends below the highest of the last few energies (the non-monotone rule of
/// Grippo, Lampariello and Lucidi, SIAM J. Numer. Anal. 23, 707 (1986)), and otherwise halved
/// until Pi drops. A trust region of one Verlet skin keeps any grain from jumping through a
/// neighbour. The directions reuse work near the solution (newton_direction.hpp).
///
/// Near the end, a step that changed a few contacts is followed by steps of the grains near them
/// alone, the rest of the pile held (local_relax.hpp): the last contacts to open often do so one
/// after another, a few per whole-pile step.
///
/// A pile that is its own mirror image (energy/mirror_symmetry.hpp: the paper's piles) stays
/// symmetric under these steps, so they are solved on the symmetric block of H alone, half the
/// unknowns.
///
/// A grain that touches nothing (above a hole, or pushed off by grown neighbours) has no
/// stiffness: its step is set apart as a straight fall onto its neighbours (setRattlersApart), so
/// that it does not shrink the whole pile's step; a static state has no such grain.
///
/// The first step may hold pairs closed that are open (HeldPairs, energy/pile_energy.hpp): from
/// the untouched lattice the touching ones, from an estimate the ones it expects closed where its
/// own Hessian is not positive definite (NewtonStart, scenario/coarse_start.hpp).
///
/// At the end H itself must factorise as positive definite (Sylvester's inertia: a true minimum;
/// not checked where RelaxSettings::checkMinimum is off), or, at a symmetric state, both its
/// symmetric and its antisymmetric block. Otherwise the state is a saddle (or a minimum among the
/// symmetric states alone), the iteration goes on with the whole H, and: inverse iteration on
/// (H + sigma M)^-1 M finds the direction of most negative curvature, a line search along it
/// lowers Pi, and the minimisation starts again. Where no step along it lowers Pi the run ends,
/// static but not verified.

#include <Eigen/Core>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "granpile/energy/mirror_symmetry.hpp"
#include "granpile/energy/pile_energy.hpp"
#include "granpile/relax/newton_direction.hpp"
#include "granpile/relax/relaxer.hpp"

namespace granpile {

/// Where Newton starts: the untouched lattice, or an estimate of the static state.
struct NewtonStart {
  /// The start is the untouched lattice, so the first step closes the touching contacts and a
  /// nonlinear law starts from the linear one.
  bool fromLattice = true;
  /// From an estimate: the pairs it expects closed, which the first step may hold closed (empty:
  /// none). Freed after the first step.
  std::vector<IndexPair> closedAtStart;
};

class NewtonRelaxer final : public Relaxer {
 public:
  NewtonRelaxer(World world, RelaxSettings settings, NewtonStart start);

  RelaxResult relax(const CheckCallback& onCheck) override;
  StateCheck check() override;
  RelaxState state() const override;
  void restore(const RelaxState& state) override;
  /// The next relax() starts from the resized pile as an estimate, not from the lattice.
  void resized() override;

 private:
  // One iteration's way on; each returns whether the iteration goes on.
  enum class Next { Iterate, Finish };

  void setUp();
  std::unique_ptr<DirectionSolver> makeSolver() const;
  double residualOf(const Eigen::VectorXd& g) const;
  bool stagnated(double residual);
  void moveTo(const Eigen::VectorXd& x);
  void assemble(const HeldPairs& held);
  const Eigen::VectorXd& systemMass() const;
  long factorisations() const { return retiredFactorisations_ + solver_->factorisations(); }
  void noteFactorisation();
  // The first step's held pairs: whether it holds, and which.
  bool holdsAtStart(double residual, bool& factorisedExact);
  std::vector<char> pairsToHold();
  // The end: a verified minimum, or a saddle escaped.
  bool atMinimum();
  void leaveSymmetricBlock(const HeldPairs& held = {});
  bool setRattlersApart(const HeldPairs& held, Eigen::VectorXd& gradient);
  Next escapeSaddle();
  double escapeShift();
  // A Newton step: its direction, the line search along it, and a longer step where the energy
  // is nearly linear along it.
  Next newtonStep(const Eigen::VectorXd& g, double residual, bool holding, const HeldPairs& held,
                  bool factorisedExact);
  Eigen::VectorXd direction(const Eigen::VectorXd& g, double residual, bool holding,
                            const HeldPairs& held, bool factorisedExact);
  bool lineSearch(const Eigen::VectorXd& d, double slope, double whole, bool& tookWhole);
  void extendStep(const Eigen::VectorXd& d, double whole);
  // Conjugate gradients on the last factorisation, and the local steps after a step.
  const std::vector<char>& closedAt();
  bool fewContactsChanged();
  void relaxNearChanges(const std::vector<char>& closedBefore, double residual);
  RelaxResult finish(RelaxEnding ending);
  void releaseWork();

  NewtonStart start_;
  NewtonReport report_;
  std::string reason_;
  std::optional<MirrorSymmetry> mirror_;
  std::optional<PileEnergy> exact_;
  std::optional<PileEnergy> linear_;  // a nonlinear law's linear warm start
  const PileEnergy* energy_ = nullptr;
  double baseShift_ = 0.0;  // the shifts' scale, a hundredth of a contact's k/m
  double touching_ = 0.0;   // N/m, the stiffness dt was derived for
  bool nonlinearLaw_ = false;
  double diameter_ = 0.0;
  // The linear algebra's space: the symmetric coordinates y (u = P y) while symmetric_ is set,
  // with the block P^T H P and the masses P^T M P, or all the unknowns.
  std::optional<MirrorBasis> symmetric_;
  Eigen::VectorXd reducedMass_;
  Eigen::VectorXd pairWeight_;  // P^T P, to project a displacement onto the symmetric ones
  std::unique_ptr<DirectionSolver> solver_;
  long retiredFactorisations_ = 0;  // of the solvers before solver_
  long retiredCgIterations_ = 0;
  // H, or while symmetric_ is set its block P^T H P, written straight from the pairs.
  HessianPattern h_;
  long hPattern_ = -1;  // the neighbour-list build h_ was made for
  Eigen::VectorXd x_;   // the displacements
  double pi_ = 0.0;
  std::deque<double> recent_;    // the last accepted energies
  Eigen::VectorXd xFactorised_;  // where the last factorisation was made, for the pairs of
  long patternFactorised_ = -1;  // this neighbour-list build
  long factorisationsSeen_ = 0;
  long maxChangedForCg_ = 0;     // lowered below the count of each failed attempt
  long changedForCg_ = 0;        // the count the last attempt was made after
  std::vector<char> closedAtX_;  // the pairs closed at x_, once per iteration; empty: not yet
  RelaxProgress progress_;       // by iteration
  double energyScale_ = 0.0;     // J, the pile's weight times a diameter
};

}  // namespace granpile
