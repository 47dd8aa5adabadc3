#pragma once
/// From a ScenarioSpec to a runnable World + RelaxSettings, with every derived value explained.
///
/// planRun() first checks every value's range and the options' consistency, then derives what
/// the scenario left open (docs/physics.md, "Derived parameters"):
///  - k_e from the largest static overlap: the bottom contacts under the pile's centre carry
///    about f_max = (H-1) m g / sqrt(3), so k_e = f_max / (max_overlap d0)^(1+e);
///  - the linearised contact stiffness k_lin = (1+e) k_e delta^e at that overlap, and the
///    contact duration of two mobile grains t_c = pi sqrt((m/2)/k_lin);
///  - mu_e from a restitution or damping ratio: mu_e delta^e = 2 zeta sqrt(k_lin m/2);
///  - dt = t_c/50, or smaller where the dashpot of the stiffest lattice mode needs it, checked
///    against the Gear scheme's stability on that damped mode (integrate/gear5_stability.hpp);
///  - the global damping and the gravity ramp from the slowest vertical mode of the pile's
///    central column, omega_1 = pi/(2(H-1)) sqrt(1.5 k_lin/m).
/// Any InputError names the key, its origin and what is allowed, before anything is simulated.

#include "granpile/relax/newton_relax.hpp"
#include "granpile/relax/relax_settings.hpp"
#include "granpile/relax/world.hpp"
#include "granpile/scenario/pile_builder.hpp"
#include "granpile/scenario/scenario_spec.hpp"

namespace granpile {

/// Values planRun() derived, recorded in summary.json.
struct DerivedParameters {
  double mass = 0.0;              ///< kg, one grain
  double stiffness = 0.0;         ///< k_e, N/m^(1+e)
  double damping = 0.0;           ///< mu_e, N s/m^(1+e)
  double linearStiffness = 0.0;   ///< k_lin at the design overlap, N/m
  double contactTime = 0.0;       ///< t_c, s
  double slowestFrequency = 0.0;  ///< omega_1, rad/s
  double designOverlap = 0.0;     ///< m, the overlap k_e was chosen for
  double linearDashpot = 0.0;     ///< c at the design overlap, N s/m: F = -k_lin delta - c delta'
  double lightestMass = 0.0;      ///< kg, the least grain mass the disorder allows
};

/// Everything needed to run a scenario.
struct RunPlan {
  ScenarioSpec spec;          ///< the scenario as given
  Pile30Spec pile;            ///< the resolved pile geometry
  World world;                ///< the pile at rest
  RelaxSettings settings;     ///< fully resolved
  DerivedParameters derived;  ///< for the record
  NewtonStart newtonStart;    ///< Newton's start (scenario/coarse_start.hpp: an estimate)
  /// disorder.protocol = "grow": every particle's final diameter, reached in
  /// disorder.steps increments after the monodisperse pile is static; empty otherwise.
  std::vector<double> growTo;
};

/// Validates `spec` and derives every setting, without building the pile (world.particles
/// stays empty); throws InputError for any bad value.
RunPlan resolveRun(const ScenarioSpec& spec);

/// resolveRun() plus the pile at rest: ready to run.
RunPlan planRun(const ScenarioSpec& spec);

/// The plan without its particles and Newton's start: what a run reports about itself, without
/// a copy of the pile.
inline RunPlan withoutParticles(const RunPlan& plan) {
  return {plan.spec,
          plan.pile,
          World{{}, plan.world.law, plan.world.friction, plan.world.gravity, plan.world.baseHeight},
          plan.settings,
          plan.derived,
          {},
          {}};
}

}  // namespace granpile
