#pragma once
/// Simulation: the one entry to a relaxation. It picks the method's Relaxer (md_relax.hpp,
/// fire_relax.hpp, newton_relax.hpp) by RelaxSettings::method and hands the calls on to it.

#include <memory>
#include <vector>

#include "granpile/relax/newton_relax.hpp"
#include "granpile/relax/relaxer.hpp"

namespace granpile {

class Simulation {
 public:
  using CheckCallback = granpile::CheckCallback;

  /// Takes the world at rest; `settings` must be fully resolved, and `start` is Newton's (the
  /// other methods ignore it). Throws InputError when the law does not act on the world's
  /// shapes (disk laws on disks, AreaLaw on polygons).
  Simulation(World world, RelaxSettings settings, NewtonStart start = {});

  /// Steps of a stepping method (MD, FIRE); throws std::logic_error for Newton.
  void advance(long steps);
  void step() { advance(1); }  ///< one step
  /// Forces, energies, residual and the abort measures at the current state.
  StateCheck check() { return relaxer_->check(); }
  /// Relaxes until static, aborted, stopped by `onCheck`, or the step limit.
  RelaxResult relax(const CheckCallback& onCheck = {}) { return relaxer_->relax(onCheck); }
  /// The closed contacts at the current state.
  std::vector<Contact> contacts() const { return relaxer_->system().contacts(); }

  /// The evolving state, for a checkpoint.
  RelaxState state() const { return relaxer_->state(); }
  /// Continues from a state taken from a Simulation of the same world and settings.
  void restore(const RelaxState& state) { relaxer_->restore(state); }

  const World& world() const { return relaxer_->system().world; }         ///< the system
  World& world() { return relaxer_->system().world; }                     ///< the system, for tests
  const RelaxSettings& settings() const { return relaxer_->settings(); }  ///< the settings
  const VerletList& neighbors() const { return relaxer_->system().neighbors; }  ///< its list
  long steps() const { return relaxer_->steps(); }  ///< steps (Newton: iterations) done
  double time() const { return static_cast<double>(steps()) * settings().dt; }  ///< s

 private:
  std::unique_ptr<Relaxer> relaxer_;
};

}  // namespace granpile
