#include "granpile/scenario/friction_plan.hpp"

#include "granpile/scenario/scenario_schema.hpp"

namespace granpile {
namespace {
void checkFriction(const ScenarioSpec& s, const PlanChecker& c) {
  const ContactSection& k = s.contact;
  const bool active = k.friction > 0.0 || k.rollingFriction > 0.0;
  for (const char* key :
       {"contact.tangential_ratio", "contact.tangential_stiffness", "contact.tangential_damping"}) {
    if (k.friction == 0.0 && c.given(key)) {
      c.fail(key, "has no effect without friction: give contact.friction > 0 as well");
    }
  }
  if (c.given("contact.tangential_ratio") && c.given("contact.tangential_stiffness")) {
    c.fail("contact.tangential_stiffness",
           "contradicts contact.tangential_ratio: give one of the two");
  }
  const bool polygons = s.pile.shape == PileShape::Polygon;
  if (polygons && c.given("contact.tangential_stiffness")) {
    c.fail("contact.tangential_stiffness",
           "applies to disks only: polygons take contact.tangential_ratio, k_t over the contact's "
           "normal stiffness (E/l) |chord|");
  }
  if (polygons && k.rollingFriction > 0.0) {
    c.fail("contact.rolling_friction",
           "applies to disks only: polygons resist rolling by their corners");
  }
  if (active && s.relax.method == RelaxMethod::Newton) {
    c.fail("relax.method",
           "= \"newton\" solves for a minimum of the potential energy, and a frictional contact "
           "has none: its force depends on the path it took (contact.friction or "
           "contact.rolling_friction > 0). Use \"md\" (the paper's procedure, with the gravity "
           "ramp) or \"fire\"");
  }
}
}  // namespace

Friction planFriction(const ScenarioSpec& spec, double stiffness, const PlanChecker& check) {
  checkFriction(spec, check);
  const ContactSection& k = spec.contact;
  Friction f;
  f.coefficient = k.friction;
  f.damping = k.tangentialDamping;
  f.rollingCoefficient = k.rollingFriction;
  // k_t = c delta^e and K_n = (1 + e) k_e delta^e: the ratio c / ((1 + e) k_e).
  if (k.tangentialStiffness) {
    f.stiffnessRatio = *k.tangentialStiffness / ((1.0 + k.exponent) * stiffness);
  } else if (k.tangentialRatio) {
    f.stiffnessRatio = *k.tangentialRatio;
  }
  return f;
}

}  // namespace granpile
