#include "granpile/scenario/run_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "granpile/contact/contact_law.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/integrate/gear5.hpp"
#include "granpile/integrate/gear5_stability.hpp"
#include "granpile/relax/md_relax.hpp"
#include "granpile/scenario/file_plan.hpp"
#include "granpile/scenario/friction_plan.hpp"
#include "granpile/scenario/pile_disorder.hpp"
#include "granpile/scenario/plan_checker.hpp"
#include "granpile/scenario/scenario_schema.hpp"

namespace granpile {
namespace {

// Tunable constants of the derived defaults (docs/physics.md explains each).
constexpr double kDefaultDampingRatio = 0.2;
constexpr double kStepsPerContact = 50.0;       // dt = t_c / 50
constexpr double kGlobalDampingPerOmega = 1.5;  // the best of those tried on the paper piles
constexpr double kRampPeriods = 0.5;            // ramp over half a period pi/omega_1
constexpr long kMinKeRisingChecks = 50;         // the KE-rising abort's least window
constexpr double kStagnantPeriods = 20.0;       // the stagnation abort's window, slowest periods
constexpr long kMinStagnantChecks = 500;        // and its least length
constexpr double kDefaultCheckEvery = 100.0;    // relax.check_every's default
constexpr double kLatticeModeFactor = 6.0;      // omega_max^2 <= 6 k_lin/m on the lattice
constexpr double kStableMargin = 0.8;           // the default dt's distance from instability

// A count of checks or steps from a ratio of times, at least `least`: a time step refused later
// (checkSettings) may make the ratio larger than a long holds (or not a number), which is then
// saturated.
long countAtLeast(long least, double ratio) {
  constexpr double kMostCount = 1e18;
  return std::max(least, static_cast<long>(ratio < kMostCount ? std::ceil(ratio) : kMostCount));
}

// The direction of the contacts that carry the pile: from a bottom grain up to a grain of layer 1.
const Vec2 kLoadDirection{0.5, 0.8660254037844386};

// E and the design overlap of a polygon pile: the 60-degree contact under the centre carries
// f_max = (E/l) A(delta) at the design approach delta (docs/physics.md).
void derivePolygonContact(const ScenarioSpec& spec, const Pile30Spec& pile, double maxForce,
                          DerivedParameters& d) {
  const PolygonGrain& grain = *pile.polygon;
  const double scale = 2.0 * pileGrainShape(grain, pile.diameter).circumradius();
  const auto area = [&](double depth) {
    return latticeOverlap(grain, pile.diameter, kLoadDirection, depth).area;
  };
  if (spec.contact.modulus) {
    d.stiffness = *spec.contact.modulus;
    double lo = 0.0, hi = 0.5 * pile.diameter;  // the force grows with the depth: bisect
    for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (d.stiffness / scale * area(mid) < maxForce ? lo : hi) = mid;
    }
    d.designOverlap = hi;
  } else {
    d.designOverlap = spec.contact.maxOverlap * pile.diameter;
    d.stiffness = maxForce * scale / area(d.designOverlap);
  }
}

// Each key's own range was checked by the parser (scenario_schema.cpp); these checks involve
// two or more keys. The disorder's keys against each other and the pile; vacancies against the
// lattice.
void checkDisorder(const ScenarioSpec& s, const PlanChecker& c) {
  const DisorderSection& d = s.disorder;
  const bool bidisperse = d.distribution == SizeDistribution::Bidisperse;
  for (const char* key : {"disorder.fraction", "disorder.ratio"}) {
    if (!bidisperse && c.given(key)) {
      c.fail(key, "applies to disorder.distribution = \"bidisperse\" only");
    }
  }
  if (bidisperse && c.given("disorder.size")) {
    c.fail("disorder.size",
           "has no meaning for disorder.distribution = \"bidisperse\", whose "
           "sizes are disorder.ratio d0 and d0");
  }
  if (d.distribution == SizeDistribution::Gaussian && !(3.0 * d.size < 1.0)) {
    c.fail("disorder.size", fmt::format("= {} lets a gaussian diameter reach 0 within its 3 r "
                                        "truncation: give r < 1/3",
                                        d.size));
  }
  const bool disordered = isDisordered(d);
  if (disordered && s.pile.shape == PileShape::Polygon) {
    c.fail("disorder.size", "applies to disks only (pile.shape = \"disk\")");
  }
  const long layers = pileLayerCount(s.pile.bottomCount);
  for (std::size_t k = 0; k < s.pile.vacancies.size(); ++k) {
    const auto [row, index] = s.pile.vacancies[k];
    const long count = s.pile.bottomCount - 3 * row;
    const std::string entry = fmt::format("entry {} = [{}, {}]", k + 1, row, index);
    if (row < 1 || row >= layers) {
      c.fail("pile.vacancies",
             fmt::format("{}: row {} is not a mobile row (1 to {})", entry, row, layers - 1));
    }
    if (index < 0 || index >= count) {
      c.fail("pile.vacancies", fmt::format("{}: row {} has grains 0 to {}", entry, row, count - 1));
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (s.pile.vacancies[j] == s.pile.vacancies[k]) {
        c.fail("pile.vacancies", fmt::format("{}: the same grain as entry {}", entry, j + 1));
      }
    }
  }
}

void checkConsistency(const ScenarioSpec& s, const PlanChecker& c) {
  if (s.pile.bottomSpacing && !(*s.pile.bottomSpacing < 2.0 * s.pile.diameter)) {
    c.fail("pile.bottom_spacing",
           fmt::format("must be below 2 d0 = {} m, or a grain falls through the fixed row (got {})",
                       2.0 * s.pile.diameter, *s.pile.bottomSpacing));
  }
  const bool polygons = s.pile.shape == PileShape::Polygon;
  if (polygons && s.analysis.volume == StressVolume::Voronoi) {
    c.fail("analysis.volume", "= \"voronoi\" applies to disks only (pile.shape = \"disk\")");
  }
  if (polygons && s.contact.exponent != 1.0) {
    c.fail("contact.e", fmt::format("must be 1 (the overlap-area law) for pile.shape = "
                                    "\"polygon\" (got {})",
                                    s.contact.exponent));
  }
  if (!polygons && s.contact.exponent == 1.0) {
    c.fail("contact.e",
           "= 1 is the overlap-area law of polygons: set pile.shape = \"polygon\", "
           "or choose 0 (linear) or 0.5 (hertz) for disks");
  }
  for (const char* key :
       {"pile.sides", "pile.polygon_size", "pile.angle", "contact.modulus", "contact.viscosity"}) {
    if (!polygons && c.given(key)) c.fail(key, "applies to pile.shape = \"polygon\" only");
  }
  if (polygons && c.given("contact.stiffness")) {
    c.fail("contact.stiffness", "is k_e of the disk laws: polygons take contact.modulus (N/m)");
  }
  if (polygons && c.given("contact.damping")) {
    c.fail("contact.damping", "is mu_e of the disk laws: polygons take contact.viscosity (N s/m)");
  }
  for (const char* key : {"contact.stiffness", "contact.modulus"}) {
    if (c.given(key) && c.given("contact.max_overlap")) {
      c.fail("contact.max_overlap", fmt::format("contradicts {}: give one of the two", key));
    }
  }
  const int dampingKeys = c.given("contact.damping") + c.given("contact.restitution") +
                          c.given("contact.damping_ratio") + c.given("contact.viscosity");
  if (dampingKeys > 1) {
    c.fail(c.given("contact.damping_ratio") ? "contact.damping_ratio" : "contact.restitution",
           "contradicts another contact damping key: give only one of contact.damping, "
           "contact.viscosity, contact.restitution, contact.damping_ratio");
  }
  for (const char* key : {"fields.grid", "fields.kernel"}) {
    if (!s.fields.width && c.given(key)) c.fail(key, "applies only with fields.width");
  }
  if (s.relax.method != RelaxMethod::Md && c.given("gravity.ramp_time")) {
    c.fail("gravity.ramp_time",
           fmt::format("has no meaning for relax.method = \"{}\", which minimises the energy "
                       "under full gravity",
                       choiceName("relax.method", s.relax.method)));
  }
  if (s.relax.method == RelaxMethod::Newton && polygons) {
    c.fail("relax.method",
           "= \"newton\" handles the disk laws (e = 0, 1/2) only; use \"md\" or "
           "\"fire\" for polygons");
  }
  if (s.contact.restitution && s.contact.exponent != 0.0) {
    c.fail("contact.restitution",
           "is defined only for e = 0 (with e = 1/2 the restitution depends on the impact "
           "speed); give contact.damping or contact.damping_ratio instead");
  }
}

// The contact law's constants, the contact time and the slowest mode (run_plan.hpp).
DerivedParameters deriveParameters(const ScenarioSpec& spec, const Pile30Spec& pile,
                                   const PileMeasure& measure, const PlanChecker& check) {
  DerivedParameters d;
  const double d0 = pile.diameter;
  const double e = spec.contact.exponent;
  const int layers = measure.layers;
  d.mass = measure.mass;
  d.lightestMass = measure.lightestMass;
  const double weight = d.mass * spec.gravity.g;
  const double maxForce = (layers - 1) * weight / std::sqrt(3.0);
  // What the dashpot constant multiplies at the design overlap: c = mu_e delta^e for disks,
  // (eta/l) chord for polygons.
  double dashpotPerDamping = 0.0;
  if (pile.polygon) {
    derivePolygonContact(spec, pile, maxForce, d);
    if (d.designOverlap > 0.1 * d0) {
      check.fail("contact.modulus",
                 fmt::format("= {} N/m is too soft: the grains under the pile would be pressed "
                             "{:.3g} d0 into each other (at most 0.1 d0)",
                             d.stiffness, d.designOverlap / d0));
    }
    // k_lin = dF/d(delta) = (E/l) chord. A grain that turns can press a whole side flat on a
    // side, the stiffest contact the shape can make: k_lin takes the larger of the two, so
    // that dt stays stable whatever the grains turn to.
    const ConvexPolygon shape = pileGrainShape(*pile.polygon, d0);
    const PolygonOverlap o = latticeOverlap(*pile.polygon, d0, kLoadDirection, d.designOverlap);
    double chord = length(o.chord);
    for (std::size_t k = 0; k < shape.size(); ++k) {
      chord =
          std::max(chord, length(shape.vertices()[(k + 1) % shape.size()] - shape.vertices()[k]));
    }
    const double scale = 2.0 * shape.circumradius();
    d.linearStiffness = d.stiffness / scale * chord;
    dashpotPerDamping = chord / scale;
  } else {
    if (spec.contact.stiffness) {
      d.stiffness = *spec.contact.stiffness;
      // Without gravity (a grains file) nothing presses the grains together: Hertz's
      // linearised stiffness is taken at max_overlap instead.
      d.designOverlap = maxForce > 0.0 ? std::pow(maxForce / d.stiffness, 1.0 / (1.0 + e))
                                       : spec.contact.maxOverlap * d0;
    } else {
      d.designOverlap = spec.contact.maxOverlap * d0;
      d.stiffness = maxForce / std::pow(d.designOverlap, 1.0 + e);
    }
    d.linearStiffness = (1.0 + e) * d.stiffness * std::pow(d.designOverlap, e);
    dashpotPerDamping = std::pow(d.designOverlap, e);
  }
  const double reducedMass = 0.5 * d.mass;
  d.contactTime = std::numbers::pi * std::sqrt(reducedMass / d.linearStiffness);
  const double criticalDashpot = 2.0 * std::sqrt(d.linearStiffness * reducedMass);
  if (spec.contact.damping || spec.contact.viscosity) {
    d.damping = spec.contact.damping ? *spec.contact.damping : *spec.contact.viscosity;
  } else {
    double ratio = spec.contact.dampingRatio.value_or(kDefaultDampingRatio);
    if (spec.contact.restitution) {
      const double l = std::log(*spec.contact.restitution);
      ratio = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
    }
    d.damping = ratio * criticalDashpot / dashpotPerDamping;
  }
  d.linearDashpot = d.damping * dashpotPerDamping;
  d.slowestFrequency = std::numbers::pi / (2.0 * std::max(1, layers - 1)) *
                       std::sqrt(1.5 * d.linearStiffness / d.mass);

  return d;
}

// MD's damping rate of the stiffest lattice mode: its dashpots, 6 c/m (the lattice's damping
// matrix has the stiffness matrix's pattern, c/k_lin apart), and the global damping, at the most
// the adaptive damping takes it to. FIRE and Newton have no dashpot.
double stiffestDamping(const ScenarioSpec& spec, const DerivedParameters& d) {
  if (spec.relax.method != RelaxMethod::Md) return 0.0;
  const double gamma =
      spec.relax.globalDamping.value_or(kGlobalDampingPerOmega * d.slowestFrequency);
  const bool adaptive = spec.relax.adaptiveDamping.value_or(!spec.relax.globalDamping);
  return kLatticeModeFactor * d.linearDashpot / d.lightestMass +
         (adaptive ? kMostDampingFactor : 1.0) * gamma;
}

// The period of the pile's slowest mode, in steps.
double slowestPeriodSteps(const DerivedParameters& d, const RelaxSettings& r) {
  return 2.0 * std::numbers::pi / (d.slowestFrequency * r.dt);
}

// MD and FIRE act on a check (the ramp's end, the monitors, a stop request, a checkpoint) only
// there: at least once a period of the slowest mode, or every kDefaultCheckEvery steps.
void checkCheckInterval(const DerivedParameters& d, const RelaxSettings& r,
                        const PlanChecker& check) {
  const double most = std::max(kDefaultCheckEvery, std::floor(slowestPeriodSteps(d, r)));
  if (r.method == RelaxMethod::Newton || static_cast<double>(r.checkEvery) <= most) return;
  check.fail("relax.check_every",
             fmt::format("= {} steps checks less often than once a period of the pile's slowest "
                         "mode ({:.0f} steps): the gravity ramp, the abort monitors, checkpoints "
                         "and Ctrl-C act only at checks; give at most {:.0f}",
                         r.checkEvery, slowestPeriodSteps(d, r), most));
}

// MD's damping, ramp and kinetic-energy monitor.
MdSettings mdSettings(const ScenarioSpec& spec, const DerivedParameters& d, const RelaxSettings& r,
                      const PlanChecker& check) {
  MdSettings md;
  const bool isMd = spec.relax.method == RelaxMethod::Md;
  md.globalDamping = spec.relax.globalDamping.value_or(kGlobalDampingPerOmega * d.slowestFrequency);
  // The time step shortens for a strong damping (relaxSettings), but not without end: gamma
  // must stay below 0.5 per step of t_c/50.
  const double contactStep = d.contactTime / kStepsPerContact;
  if (spec.relax.checkDt && md.globalDamping * std::max(r.dt, contactStep) > 0.5) {
    check.fail("relax.global_damping",
               fmt::format("= {:.4g} 1/s is too strong for dt = {:.4g} s: gamma dt must stay "
                           "below 0.5",
                           md.globalDamping, std::max(r.dt, contactStep)));
  }
  if (!isMd && spec.relax.adaptiveDamping.value_or(false)) {
    check.fail("relax.adaptive_damping",
               fmt::format("= true needs relax.method = \"md\" (\"{}\" has no global damping)",
                           choiceName("relax.method", spec.relax.method)));
  }
  md.adaptiveDamping = isMd && spec.relax.adaptiveDamping.value_or(!spec.relax.globalDamping);
  if (md.adaptiveDamping && md.globalDamping == 0.0) {
    check.fail("relax.adaptive_damping",
               "= true needs a positive relax.global_damping to start from (the damping stays "
               "within 1/8 and 2 times its start, so 0 would stay 0); give one, or leave "
               "relax.global_damping out");
  }
  // The adaptive damping measures every radian of the slowest mode.
  md.dampingWindow = countAtLeast(1, std::round(1.0 / (d.slowestFrequency * r.dt)));
  md.rampTime = !isMd ? 0.0  // FIRE and Newton minimise the energy under full gravity
                      : spec.gravity.rampTime.value_or(kRampPeriods * 2.0 * std::numbers::pi /
                                                       d.slowestFrequency);
  md.keOverPe = spec.relax.keOverPe;
  // A damped pile's kinetic energy may rise for up to a period of its slowest mode without
  // anything going wrong: only a longer rise means trouble.
  md.abortKeRisingChecks = spec.relax.abortKeRisingChecks.value_or(countAtLeast(
      kMinKeRisingChecks, slowestPeriodSteps(d, r) / static_cast<double>(r.checkEvery)));
  return md;
}

// The relaxation's settings: the time step and its checks, then each method's own.
RelaxSettings relaxSettings(const ScenarioSpec& spec, const DerivedParameters& d,
                            const Friction& friction, const PlanChecker& check) {
  const double d0 = spec.pile.diameter;
  RelaxSettings r;
  r.method = spec.relax.method;
  // The stiffest lattice mode: omega^2 = 6 k_lin/m, and in MD (FIRE and Newton have no
  // dashpot) the damping rate of the same mode, 6 c/m, plus the largest global damping.
  // The lightest grain's: disorder makes some grains lighter than d0's.
  // With friction each contact adds its tangential spring, which also turns both grains: on a
  // disk's spin it acts (1 + m r^2/I) = 3 times as stiffly as on its translation.
  const double tangential = friction.active() ? 3.0 * friction.stiffnessRatio : 0.0;
  const double omegaMax =
      std::sqrt(kLatticeModeFactor * d.linearStiffness * (1.0 + tangential) / d.lightestMass);
  const double damping = stiffestDamping(spec, d);
  const double largestStable =
      largestStableGearStep(omegaMax, damping, kGearStabilityLimit / omegaMax);
  const double byContact = d.contactTime / kStepsPerContact;
  r.dt = spec.relax.dt.value_or(std::min(byContact, kStableMargin * largestStable));
  if (spec.relax.checkDt && !gearStepIsStable(omegaMax, damping, r.dt)) {
    check.fail("relax.dt",
               fmt::format("= {:.4g} s is unstable for this stiffness, mass and damping: the "
                           "stiffest mode (omega = {:.4g} rad/s, damped at {:.4g} 1/s) needs "
                           "dt <= {:.4g} s; the default is {:.4g} s",
                           r.dt, omegaMax, damping, largestStable,
                           std::min(byContact, kStableMargin * largestStable)));
  }
  r.residual = spec.relax.residual;
  r.maxSteps = spec.relax.maxSteps;
  if (spec.relax.maxTime) {
    if (r.method == RelaxMethod::Newton) {
      check.fail("relax.max_time", "applies to \"md\" and \"fire\", which take time steps");
    }
    r.maxTime = *spec.relax.maxTime;
  }
  r.checkEvery = spec.relax.checkEvery;
  r.skin = spec.relax.skin * d0;
  r.abortOverlap = spec.relax.abortOverlap;
  checkCheckInterval(d, r, check);
  // A pile on its way to static halves its residual within a few periods of its slowest mode.
  r.abortStagnantChecks = spec.relax.abortStagnantChecks.value_or(countAtLeast(
      kMinStagnantChecks,
      kStagnantPeriods * slowestPeriodSteps(d, r) / static_cast<double>(r.checkEvery)));
  r.md = mdSettings(spec, d, r, check);
  r.checkMinimum = spec.relax.checkMinimum;
  r.newton.mirror = spec.relax.mirrorSymmetry;
  r.newton.factorisation = spec.relax.factorisation;
  return r;
}

// What double precision carries through a run: every derived quantity, in SI units, within these
// bounds (products and powers of them stay finite and normal), or exactly 0 where that is allowed.
constexpr double kSmallestDerived = 1e-150;
constexpr double kLargestDerived = 1e150;

struct Derived {
  const char* what;
  double value;
  const char* unit;
  bool mayBeZero;
  std::vector<const char*> keys;  // the keys it comes from
};

// Refuses a scenario whose derived quantities are not finite or not representable, naming the
// first given key they come from (each key's own range is only "> 0").
void checkRepresentable(const std::vector<Derived>& quantities, const ScenarioSpec& spec,
                        const PlanChecker& check) {
  for (const Derived& q : quantities) {
    const double v = q.value;
    const bool zeroOk = q.mayBeZero && v == 0.0;
    if (zeroOk || (std::isfinite(v) && v >= kSmallestDerived && v <= kLargestDerived)) continue;
    // The culprit: of the keys given, the one farthest from 1 in its SI value's magnitude.
    const char* key = q.keys.front();
    double farthest = -1.0;
    for (const char* k : q.keys) {
      const nlohmann::json value = findScenarioKey(k)->field.get(spec);
      if (!check.given(k) || !value.is_number()) continue;
      const double magnitude = std::abs(std::log10(std::abs(value.get<double>())));
      if (magnitude > farthest) {
        farthest = magnitude;
        key = k;
      }
    }
    std::string given;
    for (const char* k : q.keys) {
      if (check.given(k)) {
        given += fmt::format("{}{} = {}", given.empty() ? "" : ", ", k,
                             findScenarioKey(k)->field.get(spec).dump());
      }
    }
    check.fail(key, fmt::format("makes the {} {:.4g} {}, which double precision cannot carry "
                                "through a run (SI values from {:g} to {:g}); from {}",
                                q.what, v, q.unit, kSmallestDerived, kLargestDerived, given));
  }
}

const std::vector<const char*> kMassKeys = {"pile.d0", "pile.density", "pile.thickness"};

void checkDerived(const DerivedParameters& d, const ScenarioSpec& spec, const PlanChecker& check) {
  const std::vector<const char*> contact = {
      "contact.stiffness", "contact.modulus", "contact.max_overlap", "pile.d0", "pile.density",
      "pile.thickness",    "gravity.g"};
  std::vector<const char*> weight = kMassKeys;
  weight.push_back("gravity.g");
  checkRepresentable({{"grain mass", d.mass, "kg", false, kMassKeys},
                      {"grain weight", d.mass * spec.gravity.g, "N", true, weight},
                      {"design overlap", d.designOverlap, "m", false, contact},
                      {"contact stiffness", d.linearStiffness, "N/m", false, contact},
                      {"contact time", d.contactTime, "s", false, contact},
                      {"slowest frequency", d.slowestFrequency, "rad/s", false, contact},
                      {"contact damping",
                       d.damping,
                       "(SI)",
                       true,
                       {"contact.damping", "contact.viscosity", "contact.damping_ratio",
                        "contact.restitution", "pile.d0"}}},
                     spec, check);
}

void checkSettings(const RelaxSettings& r, const ScenarioSpec& spec, const PlanChecker& check) {
  checkRepresentable(
      {{"time step", r.dt, "s", false, {"relax.dt", "pile.d0", "gravity.g"}},
       {"global damping",
        r.md.globalDamping,
        "1/s",
        true,
        {"relax.global_damping", "pile.d0", "gravity.g"}},
       {"gravity ramp", r.md.rampTime, "s", true, {"gravity.ramp_time", "pile.d0", "gravity.g"}},
       {"Verlet skin", r.skin, "m", false, {"relax.skin", "pile.d0"}}},
      spec, check);
}

// The lattice's measures: its layers and the grain of d0, disorder's lightest.
PileMeasure latticeMeasure(const ScenarioSpec& spec, const Pile30Spec& pile) {
  PileMeasure m;
  m.layers = pileLayerCount(spec.pile.bottomCount);
  m.mass = grainMass(pile);
  m.lightestMass = m.mass * lightestMassFactor(spec.disorder);
  return m;
}

}  // namespace

RunPlan resolveRun(const ScenarioSpec& spec) {
  const PlanChecker check(spec);
  checkBuilderKeys(spec, check);
  checkConsistency(spec, check);
  checkDisorder(spec, check);

  RunPlan plan;
  plan.spec = spec;
  const bool file = spec.pile.builder == PileBuilder::File;
  // A grains file is read here for its masses and height; planRun() reads it again.
  const std::optional<ParticleStore> grains =
      file ? std::optional(buildFromGrainsFile(grainsFileSpec(spec))) : std::nullopt;
  const double d0 = file && !check.given("pile.d0") ? meanDiameter(*grains) : spec.pile.diameter;
  plan.pile = {spec.pile.bottomCount,
               d0,
               spec.pile.density,
               spec.pile.thickness.value_or(d0),
               spec.pile.bottomSpacing.value_or(d0),
               std::nullopt,
               spec.pile.vacancies};
  if (spec.pile.shape == PileShape::Polygon) {
    // A file's polygons: the contact constants are derived for the first grain's shape.
    const int sides = file ? static_cast<int>(grains->shapes.front().size()) : spec.pile.sides;
    plan.pile.polygon =
        PolygonGrain{sides, spec.pile.polygonSize,
                     file ? 0.0 : spec.pile.angleDegrees * std::numbers::pi / 180.0};
    try {
      if (!file) checkPolygonLattice(plan.pile);
    } catch (const InputError& error) {
      check.fail(check.given("pile.angle") ? "pile.angle" : "pile.polygon_size", error.what());
    }
  }
  const PileMeasure measure =
      file ? grainsMeasure(*grains, d0, spec.pile.file) : latticeMeasure(spec, plan.pile);
  plan.derived = deriveParameters(spec, plan.pile, measure, check);
  checkDerived(plan.derived, spec, check);
  plan.world.friction = planFriction(spec, plan.derived.stiffness, check);
  plan.settings = relaxSettings(spec, plan.derived, plan.world.friction, check);
  checkSettings(plan.settings, spec, check);
  const DerivedParameters& d = plan.derived;
  plan.world.law = makeContactLaw(spec.contact.exponent, d.stiffness, d.damping, "contact.e");
  plan.world.gravity = spec.gravity.g;
  plan.world.baseHeight = 0.0;
  return plan;
}

RunPlan planRun(const ScenarioSpec& spec) {
  RunPlan plan = resolveRun(spec);
  if (spec.pile.builder == PileBuilder::File) {
    plan.world.particles = buildFromGrainsFile(grainsFileSpec(spec));
    // The zero of the gravitational energy: the lowest centre, as the lattice's bottom row.
    const auto& z = plan.world.particles.position;
    plan.world.baseHeight =
        std::min_element(z.begin(), z.end(), [](Vec2 a, Vec2 b) { return a.z < b.z; })->z;
    return plan;
  }
  plan.world.particles = buildPile30(plan.pile);
  if (isDisordered(spec.disorder)) {
    std::vector<double> target =
        disorderedDiameters(plan.world.particles, spec.disorder, plan.pile.diameter);
    if (spec.disorder.protocol == DisorderProtocol::Initial) {
      resizeGrains(plan.world.particles, target, 1.0, plan.pile.diameter, plan.derived.mass,
                   spec.disorder.mass);
    } else {
      plan.growTo = std::move(target);
    }
  }
  return plan;
}

}  // namespace granpile
