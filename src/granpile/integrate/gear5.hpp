#pragma once
/// Fifth-order Gear predictor-corrector for second-order equations r'' = a(r, r').
///
/// The state is six scaled derivatives per particle (Allen & Tildesley, "Computer Simulation of
/// Liquids", 1987, Sect. 3.2 and App. E):
///   r0 = r, r1 = dt r', r2 = dt^2/2! r'', r3 = dt^3/3! r''', r4 = dt^4/4! r^(4), r5 = dt^5/5!
///   r^(5).
/// predict() advances them with the Taylor (Pascal-triangle) matrix; the caller then evaluates
/// the accelerations at the predicted positions and velocities, and correct() adds
/// c_k * (dt^2/2 a - r2) to each r_k. The corrector coefficients are Gear's set for
/// velocity-dependent forces (c0 = 3/20 instead of 3/16), since dashpots and the global damping
/// depend on velocity. The same scheme integrates positions (Vec2) and angles (double).

#include <array>
#include <span>
#include <vector>

#include "granpile/core/parallel.hpp"
#include "granpile/core/vec2.hpp"

namespace granpile {

/// Largest omega*dt accepted for the stiffest mode. Gear5 with the velocity-dependent
/// coefficients is only weakly stable on an undamped oscillator: its amplitude grows by less
/// than 0.3 % per period at omega dt = 0.5 but by 2.4 % at 0.7 and explodes beyond 0.8
/// (tests/unit/integrate/gear5_test.cpp measures this).
inline constexpr double kGearStabilityLimit = 0.5;

/// Gear's six-value predictor-corrector for values of type T (Vec2 or double).
template <class T>
class BasicGear5 {
 public:
  /// Gear's corrector coefficients for r'' = a(r, r') (velocity-dependent forces).
  static constexpr std::array<double, 6> kCorrector = {3.0 / 20.0,  251.0 / 360.0, 1.0,
                                                       11.0 / 18.0, 1.0 / 6.0,     1.0 / 60.0};

  /// `dt`: the time step, s.
  explicit BasicGear5(double dt);

  /// Starts from positions and velocities, with all higher derivatives zero.
  void start(std::span<const T> position, std::span<const T> velocity);
  /// Sets the k-th time derivative (k = 2..5, unscaled) of particle i, e.g. for exact starts.
  void setDerivative(int k, std::size_t i, T value);

  /// Advances the derivatives by one step; writes the predicted position and velocity.
  void predict(std::span<T> position, std::span<T> velocity);
  /// Corrects with the accelerations at the predicted state; writes position and velocity.
  void correct(std::span<const T> acceleration, std::span<T> position, std::span<T> velocity) {
    correctWith([&](std::size_t i) { return acceleration[i]; }, position, velocity);
  }
  /// The same with accelerationOf(i), called once per particle with the predicted state still
  /// in `position` and `velocity`: the acceleration is computed in the corrector's own loop,
  /// and never stored. With `predictNext`, the next step's predict() follows particle by
  /// particle in the same loop (one pass over the derivatives instead of two, the same numbers)
  /// and leaves the predicted state in `position` and `velocity`.
  template <class AccelerationOf>
  void correctWith(AccelerationOf&& accelerationOf, std::span<T> position, std::span<T> velocity,
                   bool predictNext = false) {
    if (predictNext) {
      correctLoop<true>(accelerationOf, position, velocity);
    } else {
      correctLoop<false>(accelerationOf, position, velocity);
    }
  }

  /// The time step, s.
  double dt() const { return dt_; }
  /// Sets r0..r5 (from a checkpoint) and writes the position and velocity they imply.
  void restore(const std::array<std::vector<T>, 6>& scaled, std::span<T> position,
               std::span<T> velocity);
  /// The scaled derivatives r0..r5, for checkpoints and tests.
  const std::array<std::vector<T>, 6>& scaledDerivatives() const { return r_; }

 private:
  template <bool kPredictNext, class AccelerationOf>
  void correctLoop(AccelerationOf& accelerationOf, std::span<T> position, std::span<T> velocity);
  // The Taylor (Pascal-triangle) step of particle i's derivatives.
  void predictOne(std::size_t i) {
    T& r0 = r_[0][i];
    T& r1 = r_[1][i];
    T& r2 = r_[2][i];
    T& r3 = r_[3][i];
    T& r4 = r_[4][i];
    const T r5 = r_[5][i];
    r0 += r1 + r2 + r3 + r4 + r5;
    r1 += 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5;
    r2 += 3.0 * r3 + 6.0 * r4 + 10.0 * r5;
    r3 += 4.0 * r4 + 10.0 * r5;
    r4 += 5.0 * r5;
  }
  // Gear's correction of particle i with its acceleration a.
  void correctOne(std::size_t i, T a) {
    const T delta = 0.5 * dt_ * dt_ * a - r_[2][i];
    for (int m = 0; m < 6; ++m) r_[m][i] += kCorrector[m] * delta;
  }
  // Particle i's position and velocity from its derivatives.
  void write(std::size_t i, std::span<T> position, std::span<T> velocity) const {
    position[i] = r_[0][i];
    velocity[i] = (1.0 / dt_) * r_[1][i];
  }

  double dt_;
  std::array<std::vector<T>, 6> r_;
};

template <class T>
template <bool kPredictNext, class AccelerationOf>
void BasicGear5<T>::correctLoop(AccelerationOf& accelerationOf, std::span<T> position,
                                std::span<T> velocity) {
  parallelFor(static_cast<std::ptrdiff_t>(r_[0].size()), [&](std::ptrdiff_t k) {
    const auto i = static_cast<std::size_t>(k);
    correctOne(i, accelerationOf(i));
    if constexpr (kPredictNext) predictOne(i);
    write(i, position, velocity);
  });
}

/// Positions and velocities.
using Gear5 = BasicGear5<Vec2>;
/// Angles and angular velocities.
using AngularGear5 = BasicGear5<double>;

extern template class BasicGear5<Vec2>;
extern template class BasicGear5<double>;

}  // namespace granpile
