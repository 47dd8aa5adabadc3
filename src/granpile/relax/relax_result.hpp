#pragma once
/// What a relaxation reports: a look at the state at each check, and how it ended.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granpile/core/index_pair.hpp"
#include "granpile/linalg/sparse_cholesky.hpp"

namespace granpile {

/// One look at the state, taken every RelaxSettings::checkEvery steps.
struct StateCheck {
  long step = 0;                   ///< steps (Newton: iterations) done
  double time = 0.0;               ///< s, simulated time
  double kineticEnergy = 0.0;      ///< J, of the mobile particles
  double potentialEnergy = 0.0;    ///< J, gravitational (above the bottom row) plus elastic
  double keOverPe = 0.0;           ///< E_kin / E_pot
  double maxResidual = 0.0;        ///< max |F_i| / (m_i g) over mobile particles (no damping)
  double maxTorqueResidual = 0.0;  ///< max |tau_i| / (m_i g r_i) over mobile polygons
  double maxOverlapRatio = 0.0;    ///< largest overlap / smaller diameter
  IndexPair maxOverlapPair;        ///< where that overlap is
  long nonFiniteParticle = -1;     ///< a particle with a non-finite position or force, or -1
  long escapedParticle = -1;       ///< a mobile particle outside the domain, or -1
  bool rampDone = false;           ///< gravity has reached its final value
  double globalDamping = 0.0;      ///< MD: gamma from here to the next check, 1/s
};

/// Called after every check; returning false stops the run (RelaxEnding::Stopped).
using CheckCallback = std::function<bool(const StateCheck&)>;

/// How a relaxation ended.
enum class RelaxEnding { Static, StepLimit, TimeLimit, Aborted, Stopped };

/// What Newton's method reports of its run (newton_relax.hpp).
struct NewtonReport {
  std::vector<double> residuals;      ///< max |F_i|/(m_i g) at each iteration
  long negativeCurvatureEscapes = 0;  ///< saddles left along a negative curvature
  bool minimumVerified = false;       ///< the Hessian is positive definite at the end
  /// The pile was its own mirror image, and the iteration ended in its symmetric displacements.
  bool mirrorSymmetric = false;
  /// The first step held contacts closed: the touching ones of a lattice start, or those an
  /// estimate expects where its Hessian was not positive definite.
  bool heldAtStart = false;
  double residualFromPositions = 0.0;                ///< the residual recomputed from the positions
  CholeskyKind cholesky = CholeskyKind::Simplicial;  ///< the factorisation it used
  long factorisations = 0;                           ///< sparse factorisations done
  long cgIterations = 0;                             ///< conjugate-gradient iterations done
  long localIterations = 0;                          ///< steps of the grains near changed contacts
  long rattlerSteps = 0;  ///< steps of grains that touched nothing, set apart (newton_relax.cpp)
};

/// The result of a relaxation.
struct RelaxResult {
  StateCheck last;                              ///< the final check
  RelaxEnding ending = RelaxEnding::StepLimit;  ///< why it ended
  std::string reason;                           ///< for Aborted: what went wrong, step and particle
  std::optional<NewtonReport> newton;  ///< Newton's own report; empty for the other methods
  /// At a static end of a disk pile with RelaxSettings::checkMinimum: whether the state is a
  /// verified minimum of the energy (Newton's own check); empty where it was not checked.
  std::optional<bool> minimumVerified;
  bool converged() const { return ending == RelaxEnding::Static; }  ///< reached static state
};

}  // namespace granpile
