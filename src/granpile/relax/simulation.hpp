#pragma once
/// Simulation: the one entry to a relaxation. It picks the method's Relaxer (md_relax.hpp,
/// fire_relax.hpp, newton_relax.hpp) by RelaxSettings::method and hands the calls on to it.

#include <memory>
#include <optional>
#include <vector>

#include "granpile/relax/minimum_check.hpp"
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
  /// Whether the current state is a minimum of the energy (relax/minimum_check.hpp); empty for
  /// polygons, which have no Hessian.
  std::optional<bool> isAtMinimum() const {
    if (relaxer_->system().rotates) return std::nullopt;
    return isEnergyMinimum(relaxer_->system());
  }
  /// The closed contacts at the current state.
  std::vector<Contact> contacts() const { return relaxer_->system().contacts(); }

  /// The evolving state, for a checkpoint.
  RelaxState state() const {
    RelaxState s = relaxer_->state();
    s.stage = stage_;
    return s;
  }
  /// Continues from a state taken from a Simulation of the same world and settings (and the
  /// same grain sizes: those of its stage).
  void restore(const RelaxState& state) {
    relaxer_->restore(state);
    stage_ = state.stage;
  }
  /// After the caller changed the grains' sizes or masses (world()): the neighbour list and the
  /// monitors follow, and `stage` is recorded in the states it gives.
  void resized(long stage) {
    relaxer_->resized();
    stage_ = stage;
  }
  long stage() const { return stage_; }  ///< the stage of the last resizing, 0 before any

  const World& world() const { return relaxer_->system().world; }  ///< the system
  World& world() { return relaxer_->system().world; }              ///< the system, to change it
  const RelaxSettings& settings() const { return relaxer_->settings(); }        ///< the settings
  const VerletList& neighbors() const { return relaxer_->system().neighbors; }  ///< its list
  long steps() const { return relaxer_->steps(); }  ///< steps (Newton: iterations) done
  double time() const { return static_cast<double>(steps()) * settings().dt; }  ///< s

 private:
  std::unique_ptr<Relaxer> relaxer_;
  long stage_ = 0;
};

}  // namespace granpile
