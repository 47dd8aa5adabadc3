#pragma once
/// relaxAround: Newton's steps on the grains near a few contacts that changed state, the rest of
/// the pile held.
///
/// Near the end of a large pile's Newton iteration its contacts open one after another along a
/// lattice line, two to four per iteration, like a crack that runs: each
/// whole-pile step sees the contacts its last step opened, and the load they shed opens the next
/// ones, and each such step costs a factorisation of the whole Hessian. Here the grains
/// within a few diameters of the changed contacts take Newton steps of their own, on their block
/// of H with every other grain held, at the cost of a small factorisation each: the crack runs to
/// its end, and the pile's next step sees that.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "granpile/core/index_pair.hpp"
#include "granpile/core/vec2.hpp"
#include "granpile/energy/pile_energy.hpp"

namespace granpile {

struct LocalRelaxSettings {
  double radius = 0.0;      ///< m: the grains this close to a changed pair's grains move
  double gravity = 0.0;     ///< m/s^2, for the residual in weights
  double tolerance = 0.0;   ///< the region's largest net force to reach, in weights
  int maxIterations = 0;    ///< its Newton steps at most
  double maxStep = 0.0;     ///< m: no grain moves further in one step (a trust region)
  double shiftScale = 0.0;  ///< 1/s^2: the first shift mu of H + mu M where H is not definite
};

struct LocalRelaxResult {
  long grains = 0;        ///< in the region
  long iterations = 0;    ///< Newton steps taken
  double residual = 0.0;  ///< the region's largest net force at the end, in weights
};

/// Lowers `energy` at displacements u (PileEnergy's unknowns) over the mobile grains within
/// settings.radius of the grains of pairs[changed[k]], by Newton steps on their block of H with
/// a monotone line search, until their largest net force is below settings.tolerance weights or
/// settings.maxIterations steps. `positions` are the particles' current positions.
LocalRelaxResult relaxAround(const PileEnergy& energy, std::span<const IndexPair> pairs,
                             std::span<const std::size_t> changed,
                             const std::vector<Vec2>& positions, const LocalRelaxSettings& settings,
                             Eigen::VectorXd& u);

}  // namespace granpile
