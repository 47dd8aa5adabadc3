#include "granpile/scenario/scenario_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <type_traits>

#include "granpile/contact/contact_law.hpp"

namespace granpile {
namespace {

Allowed positive() {
  return {"> 0", [](double v) { return v > 0.0; }, {}};
}
Allowed nonNegative() {
  return {">= 0", [](double v) { return v >= 0.0; }, {}};
}
// lo < v <= hi when lowOpen, lo <= v <= hi otherwise (the upper end is always closed).
Allowed between(double lo, double hi, bool lowOpen) {
  return {fmt::format("in {}{}, {}]", lowOpen ? "(" : "[", lo, hi),
          [=](double v) { return (lowOpen ? v > lo : v >= lo) && v <= hi; },
          {}};
}
Allowed below(double lo, double hi) {
  return {fmt::format("in [{}, {})", lo, hi), [=](double v) { return v >= lo && v < hi; }, {}};
}

// An enumerated text key: its choices, in the order of the enum it sets.
Allowed oneOf(std::vector<std::string_view> choices) {
  std::string text;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    text += fmt::format("{}\"{}\"",
                        k == 0                    ? ""
                        : k + 1 == choices.size() ? " or "
                                                  : ", ",
                        choices[k]);
  }
  return {text, {}, std::move(choices)};
}

template <class T>
void assign(T& to, const KeyValue& v) {
  if constexpr (std::is_enum_v<T>) {
    to = static_cast<T>(std::get<long>(v));
  } else if constexpr (std::is_same_v<T, bool>) {
    to = std::get<bool>(v);
  } else if constexpr (std::is_integral_v<T>) {
    to = static_cast<T>(std::get<long>(v));
  } else if constexpr (std::is_floating_point_v<T>) {
    to = std::get<double>(v);
  } else if constexpr (std::is_same_v<T, IntegerPairs>) {
    to = std::get<IntegerPairs>(v);
  } else {
    to = std::get<std::string>(v);
  }
}
template <class T>
void assign(std::optional<T>& to, const KeyValue& v) {
  T value{};
  assign(value, v);
  to = value;
}
template <class T>
nlohmann::json echo(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<long>(value);
  } else {
    return value;
  }
}
template <class T>
nlohmann::json echo(const std::optional<T>& value) {
  return value ? echo(*value) : nlohmann::json(nullptr);
}

// The key's value is spec.*Section.*Member.
template <auto Section, auto Member>
KeyField field() {
  return {[](ScenarioSpec& s, const KeyValue& v) { assign(s.*Section.*Member, v); },
          [](const ScenarioSpec& s) { return echo(s.*Section.*Member); }};
}
// The key's value is spec.*Member.
template <auto Member>
KeyField topField() {
  return {[](ScenarioSpec& s, const KeyValue& v) { assign(s.*Member, v); },
          [](const ScenarioSpec& s) { return echo(s.*Member); }};
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string_view leafOf(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

using S = ScenarioSpec;

// [pile] and the scenario's name.
std::vector<ScenarioKey> pileKeys() {
  return {
      {"name",
       KeyType::Text,
       "-",
       {},
       "\"pile\"",
       "free text echoed in summary.json",
       topField<&S::name>()},
      {"pile.builder", KeyType::Text, "-", oneOf({"lattice", "file"}), "\"lattice\"",
       "where the grains come from: \"lattice\", the paper's 30-degree pile of pile.L; "
       "\"file\", the grains of pile.file",
       field<&S::pile, &PileSection::builder>()},
      {"pile.file",
       KeyType::Text,
       "-",
       {},
       "-",
       "\"file\": a CSV of grains, columns id, x, z, d, fixed (and vx, vz, omega; polygons: "
       "sides, angle), SI units, relative to the scenario's folder; particles.csv is one",
       field<&S::pile, &PileSection::file>()},
      {"pile.L", KeyType::Integer, "-", between(4, 10000, false), "100",
       "particles in the fixed bottom row; H = floor((L-1)/3)+1 layers",
       field<&S::pile, &PileSection::bottomCount>()},
      {"pile.d0", KeyType::Number, "m", positive(), "1.5e-3", "grain diameter",
       field<&S::pile, &PileSection::diameter>()},
      {"pile.density", KeyType::Number, "kg/m^3", positive(), "2500", "material density",
       field<&S::pile, &PileSection::density>()},
      {"pile.thickness", KeyType::Number, "m", positive(), "d0",
       "out-of-plane thickness: mass = density * (pi d0^2/4) * thickness",
       field<&S::pile, &PileSection::thickness>()},
      {"pile.bottom_spacing", KeyType::Number, "m", positive(), "d0",
       "centre spacing of the fixed bottom row (< 2 d0)",
       field<&S::pile, &PileSection::bottomSpacing>()},
      {"pile.shape", KeyType::Text, "-", oneOf({"disk", "polygon"}), "\"disk\"",
       "grain shape: \"disk\", or \"polygon\" (regular polygons, contact.e = 1)",
       field<&S::pile, &PileSection::shape>()},
      {"pile.sides", KeyType::Integer, "-", between(3, 64, false), "12",
       "polygons: number of vertices", field<&S::pile, &PileSection::sides>()},
      {"pile.polygon_size", KeyType::Text, "-", oneOf({"circumscribed", "inscribed"}),
       "\"circumscribed\"",
       "polygons: d0 is the diameter of the circle through the vertices (\"circumscribed\") "
       "or touching the sides (\"inscribed\")",
       field<&S::pile, &PileSection::polygonSize>()},
      {"pile.angle", KeyType::Number, "degree", between(-360, 360, false), "0",
       "polygons: direction of one vertex, counterclockwise from +x (0: corners face the "
       "lattice neighbours)",
       field<&S::pile, &PileSection::angleDegrees>()},
      {"pile.vacancies",
       KeyType::IntegerPairs,
       "-",
       {},
       "[]",
       "grains removed from the lattice, [[row, index], ...]: row M >= 1, index from the left "
       "from 0",
       field<&S::pile, &PileSection::vacancies>()},
  };
}

// [disorder]
std::vector<ScenarioKey> disorderKeys() {
  return {
      {"disorder.size", KeyType::Number, "-", below(0, 1), "0",
       "r: d_i = d0 (1 + xi_i) for every mobile grain, xi_i uniform in [-r/2, r/2] (gaussian: "
       "r is the standard deviation, truncated at 3 r)",
       field<&S::disorder, &DisorderSection::size>()},
      {"disorder.distribution", KeyType::Text, "-", oneOf({"uniform", "gaussian", "bidisperse"}),
       "\"uniform\"",
       "how xi is drawn; \"bidisperse\": disorder.fraction of the grains have "
       "disorder.ratio d0, the others d0",
       field<&S::disorder, &DisorderSection::distribution>()},
      {"disorder.fraction", KeyType::Number, "-", between(0, 1, false), "0.5",
       "bidisperse: the share of grains of disorder.ratio d0",
       field<&S::disorder, &DisorderSection::fraction>()},
      {"disorder.ratio", KeyType::Number, "-", between(0.5, 2, false), "1",
       "bidisperse: their diameter over d0", field<&S::disorder, &DisorderSection::ratio>()},
      {"disorder.seed", KeyType::Integer, "-", between(0, 9.007199254740992e15, false), "1",
       "the random seed: the same seed gives the same pile on any machine and thread count",
       field<&S::disorder, &DisorderSection::seed>()},
      {"disorder.mass", KeyType::Text, "-", oneOf({"area", "constant"}), "\"area\"",
       "grain masses follow the area at pile.density (\"area\") or stay that of d0",
       field<&S::disorder, &DisorderSection::mass>()},
      {"disorder.protocol", KeyType::Text, "-", oneOf({"grow", "initial"}), "\"grow\"",
       "\"grow\": settle the monodisperse pile, then change the diameters from d0 to d_i in "
       "disorder.steps increments, relaxing after each; \"initial\": the sizes from the start",
       field<&S::disorder, &DisorderSection::protocol>()},
      {"disorder.steps", KeyType::Integer, "-", between(1, 1000, false), "10",
       "\"grow\": the number of increments", field<&S::disorder, &DisorderSection::steps>()},
      {"disorder.bottom",
       KeyType::Boolean,
       "-",
       {},
       "false",
       "whether the fixed bottom row is disordered too",
       field<&S::disorder, &DisorderSection::bottom>()},
  };
}

// [contact]
std::vector<ScenarioKey> contactKeys() {
  return {
      {"contact.e",
       KeyType::Number,
       "-",
       {"one of " + supportedExponents(), [](double v) { return isSupportedExponent(v); }, {}},
       "0",
       "exponent e = e1 = e2 of Eqs. (1) and (2): the contact law; 1: the overlap-area law of "
       "polygons",
       field<&S::contact, &ContactSection::exponent>()},
      {"contact.stiffness", KeyType::Number, "N/m^(1+e)", positive(), "from max_overlap",
       "disks: k_e of Eq. (1); excludes contact.max_overlap",
       field<&S::contact, &ContactSection::stiffness>()},
      {"contact.max_overlap", KeyType::Number, "d0", between(0, 0.1, true), "1e-4",
       "largest static overlap (polygons: depth 2A/chord) wanted; k_e or E is derived from "
       "the pile's weight",
       field<&S::contact, &ContactSection::maxOverlap>()},
      {"contact.damping", KeyType::Number, "N s/m^(1+e)", nonNegative(), "from damping_ratio",
       "disks: mu_e of Eq. (2)", field<&S::contact, &ContactSection::damping>()},
      {"contact.restitution", KeyType::Number, "-", between(0, 1, true), "-",
       "restitution of a head-on impact of two grains, gives mu_e (e = 0 only)",
       field<&S::contact, &ContactSection::restitution>()},
      {"contact.damping_ratio", KeyType::Number, "-", below(0, 1), "0.2",
       "mu_e (polygons: eta) as a fraction of critical damping of a contact at the design "
       "overlap",
       field<&S::contact, &ContactSection::dampingRatio>()},
      {"contact.modulus", KeyType::Number, "N/m", positive(), "from max_overlap",
       "polygons: E of f = (E/l) A, the overlap-area law; excludes contact.max_overlap",
       field<&S::contact, &ContactSection::modulus>()},
      {"contact.viscosity", KeyType::Number, "N s/m", nonNegative(), "from damping_ratio",
       "polygons: eta of the dashpot (eta/l) dA/dt",
       field<&S::contact, &ContactSection::viscosity>()},
      {"contact.friction", KeyType::Number, "-", nonNegative(), "0",
       "mu of Coulomb friction, |F_t| <= mu |F_n|, with a tangential spring that remembers each "
       "contact's history (Cundall-Strack); 0: frictionless, grains do not turn (disks)",
       field<&S::contact, &ContactSection::friction>()},
      {"contact.tangential_ratio", KeyType::Number, "-", positive(), "2/7",
       "k_t / K_n: the tangential spring over the normal contact stiffness dF_n/d(delta) "
       "(Hertz: k_t grows as sqrt(delta), Mindlin's form); excludes contact.tangential_stiffness",
       field<&S::contact, &ContactSection::tangentialRatio>()},
      {"contact.tangential_stiffness", KeyType::Number, "N/m^(1+e)", positive(), "-",
       "disks: k_t = this delta^e (linear: N/m); excludes contact.tangential_ratio",
       field<&S::contact, &ContactSection::tangentialStiffness>()},
      {"contact.tangential_damping", KeyType::Number, "N s/m", nonNegative(), "0",
       "gamma_t of the tangential dashpot, F_t = -k_t xi - gamma_t v_t (within the Coulomb "
       "limit)",
       field<&S::contact, &ContactSection::tangentialDamping>()},
      {"contact.rolling_friction", KeyType::Number, "-", nonNegative(), "0",
       "disks: mu_r of the rolling resistance, a spring torque limited to mu_r R* |F_n| "
       "(Ai et al. 2011, type C; R* = r_i r_j/(r_i + r_j))",
       field<&S::contact, &ContactSection::rollingFriction>()},
  };
}

// [gravity]
std::vector<ScenarioKey> gravityKeys() {
  return {
      {"gravity.g", KeyType::Number, "m/s^2", nonNegative(), "9.81",
       "final gravitational acceleration (0: none, for a pile.builder = \"file\" "
       "configuration; residuals are then relative to m 9.81 m/s^2)",
       field<&S::gravity, &GravitySection::g>()},
      {"gravity.ramp_time", KeyType::Number, "s", nonNegative(), "2 pi/omega_1",
       "time over which g rises smoothly from 0", field<&S::gravity, &GravitySection::rampTime>()},
  };
}

// [relax]
std::vector<ScenarioKey> relaxKeys() {
  return {
      {"relax.method", KeyType::Text, "-", oneOf({"md", "fire", "newton"}), "\"md\"",
       "\"md\": damped Gear MD with gravity ramped (the paper's); \"fire\": FIRE 2.0 "
       "minimisation; \"newton\": Newton's method with the exact Hessian (disks)",
       field<&S::relax, &RelaxSection::method>()},
      {"relax.dt", KeyType::Number, "s", positive(), "t_c/50",
       "time step; refused when unstable for the stiffness", field<&S::relax, &RelaxSection::dt>()},
      {"relax.check_dt",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "refuse a time step beyond the stability limit; false lets it run (and abort)",
       field<&S::relax, &RelaxSection::checkDt>()},
      {"relax.check_minimum",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "disk laws: at a static end, factorise the Hessian of the potential energy to check that "
       "the state is a minimum, not a saddle (summary.json's minimum_verified; \"newton\" "
       "leaves a saddle and goes on); false: no check",
       field<&S::relax, &RelaxSection::checkMinimum>()},
      {"relax.coarse_start",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "\"newton\": start from the static pile with L/2 (itself solved so, down to L = 25), "
       "scaled and interpolated; false: from the lattice",
       field<&S::relax, &RelaxSection::coarseStart>()},
      {"relax.factorisation", KeyType::Text, "-", oneOf({"auto", "simplicial", "supernodal"}),
       "\"auto\"",
       "\"newton\": the sparse Cholesky factorisation, \"simplicial\" (Eigen's LDL^T), "
       "\"supernodal\" (CHOLMOD's LL^T) or \"auto\" (supernodal from 10 000 unknowns of the "
       "system solved)",
       field<&S::relax, &RelaxSection::factorisation>()},
      {"relax.mirror_symmetry",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "\"newton\": a pile that is its own mirror image about x = 0 is solved in its symmetric "
       "displacements, half the unknowns, and its minimum checked on both halves of the Hessian; "
       "false: on all the unknowns",
       field<&S::relax, &RelaxSection::mirrorSymmetry>()},
      {"relax.global_damping", KeyType::Number, "1/s", nonNegative(), "1.5 omega_1",
       "global viscous damping gamma: a = F/m - gamma v (with relax.adaptive_damping, its start)",
       field<&S::relax, &RelaxSection::globalDamping>()},
      {"relax.adaptive_damping",
       KeyType::Boolean,
       "-",
       {},
       "true, false if relax.global_damping is given",
       "\"md\": after the ramp gamma follows the pile's slowest motion, 1.75 times its measured "
       "frequency; false: gamma stays fixed",
       field<&S::relax, &RelaxSection::adaptiveDamping>()},
      {"relax.ke_over_pe", KeyType::Number, "-", positive(), "1e-8",
       "static when E_kin/E_pot is below this ...", field<&S::relax, &RelaxSection::keOverPe>()},
      {"relax.residual", KeyType::Number, "-", positive(), "1e-4",
       "... and max |F_i|/(m_i g) over mobile grains is below this",
       field<&S::relax, &RelaxSection::residual>()},
      {"relax.max_steps", KeyType::Integer, "-", between(1, 1e12, false), "2000000",
       "step limit; reaching it first is exit status 3",
       field<&S::relax, &RelaxSection::maxSteps>()},
      {"relax.max_time", KeyType::Number, "s", positive(), "-",
       "\"md\" and \"fire\": stop at the first check after this much simulated time, exit "
       "status 0 (for dynamics not meant to reach static: a collision, a grain rolling)",
       field<&S::relax, &RelaxSection::maxTime>()},
      {"relax.check_every", KeyType::Integer, "-", between(1, 1e9, false), "100",
       "steps between two checks of the stop and abort criteria (MD and FIRE: at most a "
       "period of the slowest mode, or 100)",
       field<&S::relax, &RelaxSection::checkEvery>()},
      {"relax.skin", KeyType::Number, "d0", between(0, 1, true), "0.05", "Verlet-list skin",
       field<&S::relax, &RelaxSection::skin>()},
      {"relax.abort_overlap", KeyType::Number, "diameter", between(0, 1, true), "0.1",
       "abort (exit 4) when an overlap exceeds this fraction of the smaller diameter",
       field<&S::relax, &RelaxSection::abortOverlap>()},
      {"relax.abort_ke_rising_checks", KeyType::Integer, "-", between(2, 1e9, false),
       "max(50, checks in 2 pi/omega_1)",
       "abort when E_kin and E_kin + E_pot rise at this many consecutive checks after the ramp",
       field<&S::relax, &RelaxSection::abortKeRisingChecks>()},
      {"relax.abort_stagnant_checks", KeyType::Integer, "-", between(10, 1e12, false),
       "max(500, checks in 40 pi/omega_1)",
       "\"md\" and \"fire\": abort (exit 4) when the residual has not halved for this many "
       "checks under full gravity and E_kin + E_pot has not fallen by 1e-12 of E_pot: the pile is "
       "not getting closer to static",
       field<&S::relax, &RelaxSection::abortStagnantChecks>()},
  };
}

// [analysis] and [fields]: what is measured of the final state.
std::vector<ScenarioKey> analysisKeys() {
  return {
      {"analysis.volume", KeyType::Text, "-", oneOf({"lattice", "voronoi"}), "\"lattice\"",
       "each grain's volume V^(i) in the stress (Eq. 3): \"lattice\" sqrt(3)/2 d0^2 "
       "(Luding's choice), \"voronoi\" its radical Voronoi cell (disks; ended one diameter "
       "from the grain on the surface)",
       field<&S::analysis, &AnalysisSection::volume>()},
      {"fields.width", KeyType::Number, "d0", positive(), "-",
       "at the end of the run, coarse-grain its state into continuum fields with a kernel of "
       "this width (fields.csv, fields.vti; docs/physics.md); unset: none",
       field<&S::fields, &FieldsSection::width>()},
      {"fields.grid", KeyType::Number, "d0", positive(), "0.5", "the fields' grid spacing",
       field<&S::fields, &FieldsSection::grid>()},
      {"fields.kernel", KeyType::Text, "-", oneOf({"gauss", "lucy", "heaviside"}), "\"lucy\"",
       "the coarse-graining kernel (docs/physics.md)", field<&S::fields, &FieldsSection::kernel>()},
  };
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeys() {
  static const std::vector<ScenarioKey> keys = [] {
    std::vector<ScenarioKey> all;
    for (auto&& section :
         {pileKeys(), contactKeys(), gravityKeys(), relaxKeys(), analysisKeys(), disorderKeys()}) {
      all.insert(all.end(), section.begin(), section.end());
    }
    return all;
  }();
  return keys;
}

const ScenarioKey* findScenarioKey(std::string_view name) {
  for (const auto& key : scenarioKeys()) {
    if (key.name == name) return &key;
  }
  return nullptr;
}

std::string nearestScenarioKey(std::string_view name) {
  std::string_view best;
  std::size_t bestDistance = 4;  // only near misses
  for (const auto& key : scenarioKeys()) {
    // A right leaf in the wrong table ("pile.e" -> "contact.e") is the nearest miss of all.
    const bool sameLeaf =
        name.find('.') != std::string_view::npos && leafOf(key.name) == leafOf(name);
    const std::size_t d = sameLeaf ? 0 : editDistance(name, key.name);
    if (d < bestDistance) {
      bestDistance = d;
      best = key.name;
    }
  }
  return std::string(best);
}

std::string_view keyTypeName(KeyType type) {
  switch (type) {
    case KeyType::Integer:
      return "an integer";
    case KeyType::Number:
      return "a number";
    case KeyType::Boolean:
      return "a boolean";
    case KeyType::Text:
      return "a string";
    case KeyType::IntegerPairs:
      return "an array of [integer, integer] pairs";
  }
  return "a value";
}

nlohmann::json scenarioJson(const ScenarioSpec& spec) {
  nlohmann::json out = {{"source", spec.source}};
  for (const ScenarioKey& key : scenarioKeys()) {
    nlohmann::json value = key.field.get(spec);
    if (!key.allowed.choices.empty()) value = key.allowed.choices.at(value.get<std::size_t>());
    nlohmann::json* at = &out;
    std::string_view rest = key.name;
    for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      at = &(*at)[std::string(rest.substr(0, dot))];
      rest.remove_prefix(dot + 1);
    }
    (*at)[std::string(rest)] = std::move(value);
  }
  return out;
}

std::string scenarioKeysText() {
  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "  {:<28} {:<8} {:<12} {:<24} {:<18} {}\n", "key", "type", "unit", "allowed",
                 "default", "meaning");
  for (const auto& k : scenarioKeys()) {
    const std::string_view type = keyTypeName(k.type).substr(keyTypeName(k.type).find(' ') + 1);
    fmt::format_to(it, "  {:<28} {:<8} {:<12} {:<24} {:<18} {}\n", k.name, type, k.unit,
                   k.allowed.text.empty() ? "any" : k.allowed.text, k.defaultValue, k.meaning);
  }
  return out;
}

std::string scenarioKeysMarkdown() {
  std::string out =
      "# Scenario keys\n\n"
      "Generated by `granpile run --help-scenario-markdown` from the key declarations in\n"
      "`src/granpile/scenario/scenario_schema.cpp`; a test fails when this file is stale.\n"
      "Equations and derived defaults: [physics.md](physics.md). A scenario is a TOML file;\n"
      "`[pile]` holds the keys `pile.*`, and so on. `--set key=value` overrides any key.\n\n"
      "| key | type | unit | allowed | default | meaning |\n|---|---|---|---|---|---|\n";
  auto it = std::back_inserter(out);
  for (const auto& k : scenarioKeys()) {
    const std::string_view type = keyTypeName(k.type).substr(keyTypeName(k.type).find(' ') + 1);
    fmt::format_to(it, "| `{}` | {} | {} | {} | {} | {} |\n", k.name, type, k.unit,
                   k.allowed.text.empty() ? "any" : k.allowed.text, k.defaultValue, k.meaning);
  }
  return out;
}

}  // namespace granpile
