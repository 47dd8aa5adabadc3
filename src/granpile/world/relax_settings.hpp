#pragma once

#include <vector>

#include "granpile/core/index_pair.hpp"

namespace granpile {

/// How a relaxation runs and when it stops; every value is resolved (no "auto" left).
/// How the static state is sought.
enum class RelaxMethod {
  Md,      ///< damped Gear molecular dynamics, gravity ramped (the paper's method)
  Fire,    ///< FIRE 2.0 energy minimisation, full gravity, elastic forces only
  Newton,  ///< Newton's method on the potential energy with the exact Hessian (disk laws)
};

/// The sparse Cholesky factorisation behind Newton's directions (world/sparse_cholesky.hpp).
enum class CholeskyKind {
  Simplicial,  ///< Eigen's simplicial LDL^T: faster for small factors
  Supernodal,  ///< CHOLMOD's supernodal LL^T: faster for large ones
};

struct RelaxSettings {
  RelaxMethod method = RelaxMethod::Md;  ///< the relaxation method
  double dt = 0.0;                       ///< s, time step
  double globalDamping = 0.0;            ///< 1/s, gamma in a = F/m - gamma v (its start value)
  /// MD: after the ramp gamma follows the pile's slowest motion, measured every dampingWindow
  /// steps (Simulation::adaptDamping); off: gamma stays globalDamping.
  bool adaptiveDamping = false;
  long dampingWindow = 400;       ///< steps between two measurements of the slowest motion
  double rampTime = 0.0;          ///< s, gravity rises from 0 to g over this time
  double keOverPe = 1e-8;         ///< stop when E_kin/E_pot is below this ...
  double residual = 1e-4;         ///< ... and max |F_i|/(m_i g) over mobile particles is too
  long maxSteps = 1000000;        ///< stop (not converged) after this many steps
  long checkEvery = 100;          ///< steps between two checks of the stop criterion
  double skin = 0.0;              ///< m, Verlet-list skin
  double abortOverlap = 0.1;      ///< abort: an overlap above this fraction of the diameter
  long abortKeRisingChecks = 50;  ///< abort: E_kin rising at this many checks in a row
  /// Newton: the start is the untouched lattice, not an estimate of the static state, so the
  /// first step closes the touching contacts and a nonlinear law starts from the linear one.
  bool newtonFromLattice = true;
  /// Newton from an estimate (newtonFromLattice off): the pairs it expects closed, which the
  /// first step may hold closed (world/newton_relax.cpp; empty: none).
  std::vector<IndexPair> newtonClosedAtStart;
  CholeskyKind cholesky = CholeskyKind::Simplicial;  ///< Newton's factorisation
  /// Newton: at the end, factorise H to check that the state is a minimum, and leave a saddle.
  /// Off only for the smaller piles of a coarse start below pile L/2 (scenario/coarse_start.hpp).
  bool newtonVerifyMinimum = true;
  /// Newton: a pile that is its own mirror image about x = 0 is solved in its symmetric
  /// displacements while it stays symmetric (world/mirror_symmetry.hpp).
  bool newtonMirror = true;
  /// Newton: the local steps after a step that changed a few contacts (world/local_relax.hpp)
  /// run in piles of at least this many mobile grains. Below it a whole-pile step costs little
  /// more than they do: with them, L = 1000 took 3 iterations fewer in no less time, and pile 50
  /// of an L = 100 Hertz run 5 iterations instead of 7 but 7.3 ms instead of 4.9 ms; L = 3000
  /// took 6 fewer and 7-10 % less time (docs/performance.md).
  long newtonLocalMinGrains = 300000;
  /// Newton with the supernodal kind: from this many unknowns in the factorised matrix, the
  /// directions come from single-precision factors refined by conjugate gradients
  /// (world/single_supernodal.hpp), which at L = 3000 take 0.55 of the time of CHOLMOD's
  /// double-precision ones; L = 400 (26 600 unknowns) takes 0.88 of its time with them
  /// (docs/performance.md). The check of the minimum stays in double precision.
  long newtonSingleMinUnknowns = 20000;
};

}  // namespace granpile
