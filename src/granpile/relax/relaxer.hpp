#pragma once
/// Relaxer: the interface every relaxation method implements (MD, FIRE, Newton). Each owns its
/// settings, its state for checkpoints and its result; Simulation picks one by the method.

#include "granpile/relax/pile_system.hpp"
#include "granpile/relax/relax_result.hpp"
#include "granpile/relax/relax_settings.hpp"
#include "granpile/relax/relax_state.hpp"

namespace granpile {

class Relaxer {
 public:
  Relaxer(World world, RelaxSettings settings)
      : system_(std::move(world), settings.skin), settings_(std::move(settings)) {}
  virtual ~Relaxer() = default;
  Relaxer(const Relaxer&) = delete;
  Relaxer& operator=(const Relaxer&) = delete;

  /// Relaxes until static, aborted, stopped by `onCheck`, or the step limit.
  virtual RelaxResult relax(const CheckCallback& onCheck) = 0;
  /// Forces, energies, residual and the abort measures at the current state.
  virtual StateCheck check() = 0;
  /// The evolving state, for a checkpoint.
  virtual RelaxState state() const = 0;
  /// Continues from a state taken from a relaxer of the same method, world and settings; throws
  /// InputError when it does not fit (a checkpoint of another run).
  virtual void restore(const RelaxState& state) = 0;
  /// The grains' sizes or masses were changed from outside: the neighbour list is built anew,
  /// and a stepping method's not-getting-closer monitor starts over.
  virtual void resized() { system_.neighbors.build(system_.world.particles); }

  PileSystem& system() { return system_; }                     ///< the world and its list
  const PileSystem& system() const { return system_; }         ///< the world and its list
  const RelaxSettings& settings() const { return settings_; }  ///< the settings
  long steps() const { return step_; }                         ///< steps (iterations) done

 protected:
  PileSystem system_;
  RelaxSettings settings_;
  long step_ = 0;
};

/// The methods that advance in time steps (MD and FIRE): the loop of steps and checks.
class SteppedRelaxer : public Relaxer {
 public:
  using Relaxer::Relaxer;
  /// `steps` steps of the method.
  virtual void advance(long steps) = 0;
  /// Steps to the next multiple of checkEvery, checks, until static, aborted, stopped or at
  /// maxSteps.
  RelaxResult relax(const CheckCallback& onCheck) final;
  void resized() override {
    Relaxer::resized();
    progress_ = {};
  }
  double time() const { return static_cast<double>(step_) * settings_.dt; }  ///< s

 protected:
  /// After a check: the method's own measures (MD: its damping), and why the run must stop,
  /// or empty.
  virtual std::string review(StateCheck& check) = 0;
  /// Whether the check's motion is calm enough to call the state static.
  virtual bool calm(const StateCheck& check) const = 0;
  /// Why the run must stop because it no longer gets closer to static (empty while it does):
  /// under full gravity, for abortStagnantChecks checks neither has the least residual halved
  /// nor has the total energy fallen (RelaxProgress).
  std::string stagnation(const StateCheck& check);

  RelaxProgress progress_;  ///< under full gravity, by step
};

}  // namespace granpile
