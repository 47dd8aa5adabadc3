#pragma once
/// How a relaxation runs and when it stops; every value is resolved (no "auto" left, except the
/// factorisation, which Newton chooses for the system it solves). The settings every method
/// reads sit in RelaxSettings itself; each method's own sit in its own struct.

#include <limits>

#include "granpile/linalg/sparse_cholesky.hpp"

namespace granpile {

/// How the static state is sought.
enum class RelaxMethod {
  Md,      ///< damped Gear molecular dynamics, gravity ramped (the paper's method)
  Fire,    ///< FIRE 2.0 energy minimisation, full gravity, elastic forces only
  Newton,  ///< Newton's method on the potential energy with the exact Hessian (disk laws)
};

/// Damped Gear MD (md_relax.hpp).
struct MdSettings {
  double globalDamping = 0.0;  ///< 1/s, gamma in a = F/m - gamma v (its start value)
  /// After the ramp gamma follows the pile's slowest motion, measured every dampingWindow steps
  /// (MdRelaxer::adaptDamping); off: gamma stays globalDamping.
  bool adaptiveDamping = false;
  long dampingWindow = 400;       ///< steps between two measurements of the slowest motion
  double rampTime = 0.0;          ///< s, gravity rises from 0 to g over this time
  double keOverPe = 1e-8;         ///< static only when E_kin/E_pot is below this
  long abortKeRisingChecks = 50;  ///< abort: E_kin rising at this many checks in a row
};

/// Newton's factorisation: chosen by the size of the system it solves, or as given.
enum class Factorisation { Auto, Simplicial, Supernodal };

/// Newton's method (newton_relax.hpp).
struct NewtonSettings {
  Factorisation factorisation = Factorisation::Auto;  ///< its sparse Cholesky kind
  /// A pile that is its own mirror image about x = 0 is solved in its symmetric displacements
  /// while it stays symmetric (energy/mirror_symmetry.hpp).
  bool mirror = true;
  /// The local steps after a step that changed a few contacts (local_relax.hpp) run in piles of
  /// at least this many mobile grains: below it a whole-pile step costs little more than they do.
  long localMinGrains = 300000;
  /// With the supernodal kind, from this many unknowns in the factorised matrix, the directions
  /// come from single-precision factors refined by conjugate gradients
  /// (linalg/single_supernodal.hpp); the check of the minimum stays in double precision.
  long singleMinUnknowns = 20000;
};

struct RelaxSettings {
  RelaxMethod method = RelaxMethod::Md;  ///< the relaxation method
  /// s, the time step of MD and FIRE's start; Newton scales its shifts by the stiffness it was
  /// derived for (t_c = 50 dt).
  double dt = 0.0;
  double residual = 1e-4;   ///< static when max |F_i|/(m_i g) over mobile particles is below
  long maxSteps = 1000000;  ///< stop (not converged) after this many steps or iterations
  /// s: MD and FIRE stop at the first check at or after this simulated time (RelaxEnding::
  /// TimeLimit), for dynamics that are not meant to reach a static state
  double maxTime = std::numeric_limits<double>::infinity();
  long checkEvery = 100;      ///< steps between two checks of the stop criterion
  double skin = 0.0;          ///< m, Verlet-list skin (and Newton's trust region)
  double abortOverlap = 0.1;  ///< abort: an overlap above this fraction of the diameter
  /// MD and FIRE abort: this many checks under full gravity without halving the least residual
  long abortStagnantChecks = 1000000;
  /// Disk laws: check that a static end is a minimum of the energy. Newton does so itself and
  /// leaves a saddle; for MD and FIRE the run does once at its end (Simulation::isAtMinimum).
  /// Off for the smaller piles of a coarse start below pile L/2 (scenario/coarse_start.hpp).
  bool checkMinimum = true;
  MdSettings md;          ///< read by MD alone
  NewtonSettings newton;  ///< read by Newton alone
};

}  // namespace granpile
