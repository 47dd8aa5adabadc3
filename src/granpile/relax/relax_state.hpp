#pragma once
/// Everything that evolves during a run: with the scenario it continues the run. Each method's
/// part is its own; the neighbour list's is shared.

#include <algorithm>
#include <array>
#include <limits>
#include <variant>
#include <vector>

#include "granpile/contact/friction.hpp"
#include "granpile/core/index_pair.hpp"
#include "granpile/core/vec2.hpp"

namespace granpile {

/// The least residual that halved the one before it, and when (step or iteration) it came: a
/// relaxation that has not halved it for long is not getting closer to static.
struct ResidualProgress {
  double least = std::numeric_limits<double>::infinity();
  long at = 0;
  /// Notes `residual` at `now`; returns how long ago the least residual last halved.
  long since(double residual, long now) {
    if (residual < 0.5 * least) {
      least = residual;
      at = now;
    }
    return now - at;
  }
};

/// The least energy of a relaxation (MD's and FIRE's E_kin + E_pot, Newton's Pi) that fell below
/// the one before it by more than kEnergyProgress of a scale, and when: a pile that rearranges
/// (a grain rolling off a perch, an arch giving way) keeps losing energy while its residual
/// grows, and is getting closer to static; at its round-off floor the energy stays put to far
/// fewer digits.
struct EnergyProgress {
  static constexpr double kEnergyProgress = 1e-12;
  double least = std::numeric_limits<double>::infinity();
  long at = 0;
  /// Notes `energy` at `now`; returns how long ago it last fell.
  long since(double energy, double scale, long now) {
    if (energy < least - kEnergyProgress * scale) {
      least = energy;
      at = now;
    }
    return now - at;
  }
};

/// A relaxation's progress towards static: by its residual and by its energy.
struct RelaxProgress {
  ResidualProgress residual;
  EnergyProgress energy;
  /// Notes the check; returns how long ago the run last came closer by either measure.
  long since(double maxResidual, double totalEnergy, double scale, long now) {
    const long byResidual = residual.since(maxResidual, now);
    const long byEnergy = energy.since(totalEnergy, scale, now);
    return std::min(byResidual, byEnergy);
  }
};

/// The Verlet list: its pairs (with friction their contacts' springs), the positions of its last
/// build and its builds so far.
struct NeighborState {
  std::vector<IndexPair> pairs;
  std::vector<ContactSpring> springs;
  std::vector<Vec2> builtAt;
  long builds = 0;
};

/// MD's adaptive global damping: gamma now, and the state of the last measurement, which the
/// next one compares with.
struct DampingState {
  double gamma = 0.0;          ///< 1/s, the global damping now
  long measuredAt = -1;        ///< the step of the last measurement; -1: none yet
  std::vector<Vec2> position;  ///< the positions then
  std::vector<Vec2> force;     ///< the net forces then (gravity and contacts)
  std::vector<double> angle;   ///< polygons: the angles then
  std::vector<double> torque;  ///< polygons: the torques then
};

/// Damped Gear MD: the integrators' derivatives, the kinetic-energy monitor and the damping.
struct MdState {
  std::array<std::vector<Vec2>, 6> gear;    ///< Gear5 scaled derivatives r0..r5
  std::array<std::vector<double>, 6> spin;  ///< the angles' (polygons; empty for disks)
  long keRisingChecks = 0;                  ///< consecutive checks with E_kin rising
  double previousKineticEnergy = 0.0;       ///< E_kin at the previous check
  double previousTotalEnergy = 0.0;         ///< E_kin + E_pot at the previous check
  RelaxProgress progress;                   ///< after the ramp, by step
  DampingState damping;                     ///< the global damping and its last measurement
};

/// FIRE 2.0's adaptive parameters (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).
struct FireParameters {
  double dt = 0.0;         ///< s, current time step
  double alpha = 0.0;      ///< velocity-force mixing
  long positiveSteps = 0;  ///< consecutive steps with P = F.v > 0
  long negativeSteps = 0;  ///< consecutive steps with P <= 0
};

/// FIRE: the positions and fictitious velocities (angles too for polygons) and its parameters.
struct FireState {
  std::vector<Vec2> position, velocity;
  std::vector<double> angle, angularVelocity;  ///< polygons and friction; empty otherwise
  std::vector<Vec2> moved;     ///< friction: displacements since the last force evaluation
  std::vector<double> turned;  ///< friction: turns since the last force evaluation
  FireParameters parameters;
  RelaxProgress progress;  ///< by step
};

/// Newton: the iterate, at rest.
struct NewtonState {
  std::vector<Vec2> position;
};

/// The state of a run of any method.
struct RelaxState {
  long step = 0;                                         ///< steps (Newton: iterations) done
  NeighborState neighbors;                               ///< the Verlet list
  std::variant<MdState, FireState, NewtonState> method;  ///< the method's own state
  long stage = 0;  ///< the stage of the grains' sizes (Simulation::resized)
};

}  // namespace granpile
