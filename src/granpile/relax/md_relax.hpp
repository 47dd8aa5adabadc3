#pragma once
/// MdRelaxer: damped molecular dynamics by Gear's fifth-order predictor-corrector.
///
/// One step: predict (Gear5) -> refresh the Verlet list if needed -> forces at the predicted
/// state (gravity g(t) plus contacts) -> accelerations a = F/m - gamma v for mobile particles,
/// 0 for immobile ones -> correct. With MdSettings::adaptiveDamping gamma follows the slowest
/// motion of the pile after the ramp (adaptDamping). Polygons also rotate: their angles take the
/// same Gear steps with the angular acceleration tau/I - gamma omega. Gravity is ramped smoothly,
///   g(t) = g (1 - cos(pi t / T)) / 2 for t < T, g afterwards,
/// so that the pile is loaded quasi-statically and no shock wave runs through it.
///
/// Every checkEvery steps the state is checked: the stop criterion, and the signs of a run gone
/// wrong (non-finite numbers, runaway overlaps, kinetic energy rising after the ramp, a grain
/// leaving the domain, no more progress towards static), which end the run with a reason instead of
/// producing nonsense.

#include "granpile/integrate/gear5.hpp"
#include "granpile/relax/relaxer.hpp"

namespace granpile {

/// The adaptive global damping stays within this multiple of its start.
inline constexpr double kMostDampingFactor = 2.0;

class MdRelaxer final : public SteppedRelaxer {
 public:
  MdRelaxer(World world, RelaxSettings settings);

  /// `steps` steps; between two of them the corrector and the next predictor share one loop
  /// (the same numbers as one step after another, in one pass over the derivatives).
  void advance(long steps) override;
  StateCheck check() override;
  RelaxState state() const override;
  void restore(const RelaxState& state) override;

  /// g(t) of the ramp, m/s^2.
  double gravityAt(double time) const;

 private:
  std::string review(StateCheck& check) override;
  bool calm(const StateCheck& check) const override;
  // `predicted`: the last step already predicted this one; `predictNext`: predict the next one.
  void gearStep(bool predicted, bool predictNext);
  void adaptDamping();

  Gear5 gear_;
  AngularGear5 spin_;
  long keRisingChecks_ = 0;
  double previousKineticEnergy_ = 0.0;
  double previousTotalEnergy_ = 0.0;
  DampingState damping_;
};

}  // namespace granpile
