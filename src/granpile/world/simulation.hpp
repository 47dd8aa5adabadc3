#pragma once
/// Simulation: owns a World and runs damped Gear MD from rest to a static state.
///
/// One step: predict (Gear5) -> refresh the Verlet list if needed -> forces at the predicted
/// state (gravity g(t) plus contacts) -> accelerations a = F/m - gamma v for mobile particles,
/// 0 for immobile ones -> correct. With RelaxSettings::adaptiveDamping gamma follows the slowest
/// motion of the pile after the ramp (adaptDamping). Polygons also rotate: their angles take the
/// same Gear steps with the angular acceleration tau/I - gamma omega. Gravity is ramped smoothly,
///   g(t) = g (1 - cos(pi t / T)) / 2 for t < T, g afterwards,
/// so that the pile is loaded quasi-statically and no shock wave runs through it.
///
/// Every checkEvery steps the state is checked: the stop criterion, and the signs of a run gone
/// wrong (non-finite numbers, runaway overlaps, kinetic energy rising after the ramp, a grain
/// leaving the domain), which end the run with a reason instead of producing nonsense.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "granpile/contact/contact.hpp"
#include "granpile/integrate/gear5.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/world/relax_settings.hpp"
#include "granpile/world/world.hpp"

namespace granpile {

/// One look at the state, taken every RelaxSettings::checkEvery steps.
struct StateCheck {
  long step = 0;                   ///< steps done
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

/// How a relaxation ended.
enum class RelaxEnding { Static, StepLimit, Aborted, Stopped };

/// The result of a relaxation.
struct RelaxResult {
  StateCheck last;                      ///< the final check
  std::vector<double> newtonResiduals;  ///< Newton: max |F_i|/(m_i g) at each iteration
  long negativeCurvatureEscapes = 0;    ///< Newton: saddles left along a negative curvature
  bool minimumVerified = false;         ///< Newton: the Hessian is positive definite at the end
  /// Newton: the pile was its own mirror image, and the iteration ended in its symmetric
  /// displacements (world/mirror_symmetry.hpp).
  bool mirrorSymmetric = false;
  /// Newton: the first step held contacts closed (newton_relax.cpp): the touching ones of a
  /// lattice start, or those an estimate expects where its Hessian was not positive definite.
  bool heldAtStart = false;
  double residualFromPositions = 0.0;  ///< Newton: the residual recomputed from the positions
  long factorisations = 0;             ///< Newton: sparse LDL^T factorisations done
  long cgIterations = 0;               ///< Newton: conjugate-gradient iterations done
  long localIterations = 0;            ///< Newton: steps of the grains near changed contacts
  RelaxEnding ending = RelaxEnding::StepLimit;  ///< why it ended
  std::string reason;                           ///< for Aborted: what went wrong, step and particle
  bool converged() const { return ending == RelaxEnding::Static; }  ///< reached static state
};

/// FIRE 2.0's adaptive state (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).
struct FireState {
  double dt = 0.0;         ///< s, current time step
  double alpha = 0.0;      ///< velocity-force mixing
  long positiveSteps = 0;  ///< consecutive steps with P = F.v > 0
  long negativeSteps = 0;  ///< consecutive steps with P <= 0
};

/// The adaptive global damping (RelaxSettings::adaptiveDamping): gamma now, and the state of the
/// last measurement, which the next one compares with.
struct DampingState {
  double gamma = 0.0;          ///< 1/s, the global damping now
  long measuredAt = -1;        ///< the step of the last measurement; -1: none yet
  std::vector<Vec2> position;  ///< the positions then
  std::vector<Vec2> force;     ///< the net forces then (gravity and contacts)
  std::vector<double> angle;   ///< polygons: the angles then
  std::vector<double> torque;  ///< polygons: the torques then
};

/// Everything that evolves during a run: with the scenario it restarts the run bit for bit.
struct SimulationState {
  long step = 0;                            ///< steps done
  std::array<std::vector<Vec2>, 6> gear;    ///< Gear5 scaled derivatives r0..r5
  std::array<std::vector<double>, 6> spin;  ///< the angles' scaled derivatives (polygons)
  std::vector<IndexPair> pairs;             ///< the Verlet list
  std::vector<Vec2> listBuiltAt;            ///< positions at its last build
  long listBuilds = 0;                      ///< its builds so far
  long keRisingChecks = 0;                  ///< consecutive checks with E_kin rising
  double previousKineticEnergy = 0.0;       ///< E_kin at the previous check
  FireState fire;                           ///< FIRE's state (relax.method = "fire")
  DampingState damping;                     ///< the global damping and its last measurement
};

/// Damped molecular dynamics of one World.
class Simulation {
 public:
  /// Called after every check; returning false stops the run (RelaxEnding::Stopped).
  using CheckCallback = std::function<bool(const StateCheck&)>;

  /// Takes the world at rest; `settings` must be fully resolved. Throws InputError when the
  /// law does not act on the world's shapes (disk laws on disks, AreaLaw on polygons).
  Simulation(World world, RelaxSettings settings);

  /// One step of the relaxation method: a Gear predictor-corrector step, or a FIRE step.
  void step();
  /// `steps` steps; between two Gear steps the corrector and the next predictor share one loop
  /// (the same numbers as step() after step(), in one pass over the derivatives instead of two).
  void advance(long steps);
  /// Forces, energies, residual and the abort measures at the current state.
  StateCheck check();
  /// Steps until static, aborted, stopped by `onCheck`, or maxSteps.
  RelaxResult relax(const CheckCallback& onCheck = {});

  /// g(t) of the ramp, m/s^2.
  double gravityAt(double time) const;
  /// The closed contacts at the current state.
  std::vector<Contact> contacts() const;

  /// The evolving state, for a checkpoint.
  SimulationState state() const;
  /// Continues from a state taken from a Simulation of the same world and settings.
  void restore(const SimulationState& state);

  const World& world() const { return world_; }                ///< the system
  World& world() { return world_; }                            ///< the system, for tests
  const RelaxSettings& settings() const { return settings_; }  ///< the settings
  const VerletList& neighbors() const { return neighbors_; }   ///< the neighbour list
  long steps() const { return step_; }                         ///< steps done
  double time() const { return static_cast<double>(step_) * settings_.dt; }  ///< s

 private:
  void computeForces(double g);
  RelaxResult relaxByNewton(const CheckCallback& onCheck);
  // `predicted`: the last step already predicted this one; `predictNext`: predict the next one.
  void gearStep(bool predicted, bool predictNext);
  void fireStep();
  std::string abortReason(const StateCheck& check);
  void adaptDamping();

  World world_;
  RelaxSettings settings_;
  Gear5 gear_;
  AngularGear5 spin_;
  bool rotates_ = false;  // polygons: angles are integrated too
  VerletList neighbors_;
  std::vector<Vec2> acceleration_;           // FIRE's accelerations (Gear MD keeps none)
  std::vector<double> angularAcceleration_;  // FIRE's angular accelerations (polygons)
  Vec2 domainLow_, domainHigh_;
  long step_ = 0;
  long keRisingChecks_ = 0;
  double previousKineticEnergy_ = 0.0;
  ContactLaw elasticLaw_;  // the law without its dashpot: FIRE minimises the elastic energy
  FireState fire_;
  DampingState damping_;
};

}  // namespace granpile
