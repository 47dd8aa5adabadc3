#pragma once
/// The friction of a scenario: the [contact] friction keys checked against each other, the law
/// and the method, and resolved into a Friction (contact/friction.hpp).

#include "granpile/contact/friction.hpp"
#include "granpile/scenario/plan_checker.hpp"
#include "granpile/scenario/scenario_spec.hpp"

namespace granpile {

/// The friction of `spec`, whose normal law has constant `stiffness` (k_e, or E for polygons);
/// fails through `check` for keys that do not fit together.
Friction planFriction(const ScenarioSpec& spec, double stiffness, const PlanChecker& check);

}  // namespace granpile
