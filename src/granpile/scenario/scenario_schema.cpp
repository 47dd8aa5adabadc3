#include "granpile/scenario/scenario_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

#include "granpile/contact/contact_law.hpp"

namespace granpile {
namespace {

Allowed positive() {
  return {"> 0", [](double v) { return v > 0.0; }};
}
Allowed nonNegative() {
  return {">= 0", [](double v) { return v >= 0.0; }};
}
// lo < v <= hi when lowOpen, lo <= v <= hi otherwise (the upper end is always closed).
Allowed between(double lo, double hi, bool lowOpen) {
  return {fmt::format("in {}{}, {}]", lowOpen ? "(" : "[", lo, hi),
          [=](double v) { return (lowOpen ? v > lo : v >= lo) && v <= hi; }};
}
Allowed below(double lo, double hi) {
  return {fmt::format("in [{}, {})", lo, hi), [=](double v) { return v >= lo && v < hi; }};
}

double num(const KeyValue& v) {
  return std::get<double>(v);
}
long integer(const KeyValue& v) {
  return std::get<long>(v);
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

std::vector<ScenarioKey> makeKeys() {
  using S = ScenarioSpec;
  using V = KeyValue;
  return {
      {"name",
       KeyType::Text,
       "-",
       {},
       "\"pile\"",
       "free text echoed in summary.json",
       [](S& s, const V& v) { s.name = std::get<std::string>(v); }},
      {"pile.L", KeyType::Integer, "-", between(4, 10000, false), "100",
       "particles in the fixed bottom row; H = floor((L-1)/3)+1 layers",
       [](S& s, const V& v) { s.pile.bottomCount = static_cast<int>(integer(v)); }},
      {"pile.d0", KeyType::Number, "m", positive(), "1.5e-3", "grain diameter",
       [](S& s, const V& v) { s.pile.diameter = num(v); }},
      {"pile.density", KeyType::Number, "kg/m^3", positive(), "2500", "material density",
       [](S& s, const V& v) { s.pile.density = num(v); }},
      {"pile.thickness", KeyType::Number, "m", positive(), "d0",
       "out-of-plane thickness: mass = density * (pi d0^2/4) * thickness",
       [](S& s, const V& v) { s.pile.thickness = num(v); }},
      {"pile.bottom_spacing", KeyType::Number, "m", positive(), "d0",
       "centre spacing of the fixed bottom row (< 2 d0)",
       [](S& s, const V& v) { s.pile.bottomSpacing = num(v); }},
      {"pile.shape",
       KeyType::Text,
       "-",
       {},
       "\"disk\"",
       "grain shape: \"disk\", or \"polygon\" (regular polygons, contact.e = 1)",
       [](S& s, const V& v) { s.pile.shape = std::get<std::string>(v); }},
      {"pile.sides", KeyType::Integer, "-", between(3, 64, false), "12",
       "polygons: number of vertices",
       [](S& s, const V& v) { s.pile.sides = static_cast<int>(integer(v)); }},
      {"pile.polygon_size",
       KeyType::Text,
       "-",
       {},
       "\"circumscribed\"",
       "polygons: d0 is the diameter of the circle through the vertices (\"circumscribed\") "
       "or touching the sides (\"inscribed\")",
       [](S& s, const V& v) { s.pile.polygonSize = std::get<std::string>(v); }},
      {"pile.angle", KeyType::Number, "degree", between(-360, 360, false), "0",
       "polygons: direction of one vertex, counterclockwise from +x (0: corners face the "
       "lattice neighbours)",
       [](S& s, const V& v) { s.pile.angleDegrees = num(v); }},
      {"contact.e",
       KeyType::Number,
       "-",
       {"one of " + supportedExponents(), [](double v) { return isSupportedExponent(v); }},
       "0",
       "exponent e = e1 = e2 of Eqs. (1) and (2): the contact law; 1: the overlap-area law of "
       "polygons",
       [](S& s, const V& v) { s.contact.exponent = num(v); }},
      {"contact.stiffness", KeyType::Number, "N/m^(1+e)", positive(), "from max_overlap",
       "disks: k_e of Eq. (1); excludes contact.max_overlap",
       [](S& s, const V& v) { s.contact.stiffness = num(v); }},
      {"contact.max_overlap", KeyType::Number, "d0", between(0, 0.1, true), "1e-4",
       "largest static overlap (polygons: depth 2A/chord) wanted; k_e or E is derived from "
       "the pile's weight",
       [](S& s, const V& v) { s.contact.maxOverlap = num(v); }},
      {"contact.damping", KeyType::Number, "N s/m^(1+e)", nonNegative(), "from damping_ratio",
       "disks: mu_e of Eq. (2)", [](S& s, const V& v) { s.contact.damping = num(v); }},
      {"contact.restitution", KeyType::Number, "-", between(0, 1, true), "-",
       "restitution of a head-on impact of two grains, gives mu_e (e = 0 only)",
       [](S& s, const V& v) { s.contact.restitution = num(v); }},
      {"contact.damping_ratio", KeyType::Number, "-", below(0, 1), "0.2",
       "mu_e (polygons: eta) as a fraction of critical damping of a contact at the design "
       "overlap",
       [](S& s, const V& v) { s.contact.dampingRatio = num(v); }},
      {"contact.modulus", KeyType::Number, "N/m", positive(), "from max_overlap",
       "polygons: E of f = (E/l) A, the overlap-area law; excludes contact.max_overlap",
       [](S& s, const V& v) { s.contact.modulus = num(v); }},
      {"contact.viscosity", KeyType::Number, "N s/m", nonNegative(), "from damping_ratio",
       "polygons: eta of the dashpot (eta/l) dA/dt",
       [](S& s, const V& v) { s.contact.viscosity = num(v); }},
      {"gravity.g", KeyType::Number, "m/s^2", positive(), "9.81",
       "final gravitational acceleration", [](S& s, const V& v) { s.gravity.g = num(v); }},
      {"gravity.ramp_time", KeyType::Number, "s", nonNegative(), "2 pi/omega_1",
       "time over which g rises smoothly from 0",
       [](S& s, const V& v) { s.gravity.rampTime = num(v); }},
      {"relax.method",
       KeyType::Text,
       "-",
       {},
       "\"md\"",
       "\"md\": damped Gear MD with gravity ramped (the paper's); \"fire\": FIRE 2.0 "
       "minimisation; \"newton\": Newton's method with the exact Hessian (disks)",
       [](S& s, const V& v) { s.relax.method = std::get<std::string>(v); }},
      {"relax.dt", KeyType::Number, "s", positive(), "t_c/50",
       "time step; refused when unstable for the stiffness",
       [](S& s, const V& v) { s.relax.dt = num(v); }},
      {"relax.check_dt",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "refuse a time step beyond the stability limit; false lets it run (and abort)",
       [](S& s, const V& v) { s.relax.checkDt = std::get<bool>(v); }},
      {"relax.coarse_start",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "\"newton\": start from the static pile with L/2 (itself solved so, down to L = 25), "
       "scaled and interpolated; false: from the lattice",
       [](S& s, const V& v) { s.relax.coarseStart = std::get<bool>(v); }},
      {"relax.factorisation",
       KeyType::Text,
       "-",
       {},
       "\"auto\"",
       "\"newton\": the sparse Cholesky factorisation, \"simplicial\" (Eigen's LDL^T), "
       "\"supernodal\" (CHOLMOD's LL^T) or \"auto\" (supernodal from 10 000 unknowns)",
       [](S& s, const V& v) { s.relax.factorisation = std::get<std::string>(v); }},
      {"relax.mirror_symmetry",
       KeyType::Boolean,
       "-",
       {},
       "true",
       "\"newton\": a pile that is its own mirror image about x = 0 is solved in its symmetric "
       "displacements, half the unknowns, and its minimum checked on both halves of the Hessian; "
       "false: on all the unknowns",
       [](S& s, const V& v) { s.relax.mirrorSymmetry = std::get<bool>(v); }},
      {"relax.global_damping", KeyType::Number, "1/s", nonNegative(), "1.5 omega_1",
       "global viscous damping gamma: a = F/m - gamma v (with relax.adaptive_damping, its start)",
       [](S& s, const V& v) { s.relax.globalDamping = num(v); }},
      {"relax.adaptive_damping",
       KeyType::Boolean,
       "-",
       {},
       "true, false if relax.global_damping is given",
       "\"md\": after the ramp gamma follows the pile's slowest motion, 1.75 times its measured "
       "frequency; false: gamma stays fixed",
       [](S& s, const V& v) { s.relax.adaptiveDamping = std::get<bool>(v); }},
      {"relax.ke_over_pe", KeyType::Number, "-", positive(), "1e-8",
       "static when E_kin/E_pot is below this ...",
       [](S& s, const V& v) { s.relax.keOverPe = num(v); }},
      {"relax.residual", KeyType::Number, "-", positive(), "1e-4",
       "... and max |F_i|/(m_i g) over mobile grains is below this",
       [](S& s, const V& v) { s.relax.residual = num(v); }},
      {"relax.max_steps", KeyType::Integer, "-", between(1, 1e12, false), "2000000",
       "step limit; reaching it first is exit status 3",
       [](S& s, const V& v) { s.relax.maxSteps = integer(v); }},
      {"relax.check_every", KeyType::Integer, "-", between(1, 1e9, false), "100",
       "steps between two checks of the stop and abort criteria",
       [](S& s, const V& v) { s.relax.checkEvery = integer(v); }},
      {"relax.skin", KeyType::Number, "d0", between(0, 1, true), "0.05", "Verlet-list skin",
       [](S& s, const V& v) { s.relax.skin = num(v); }},
      {"relax.abort_overlap", KeyType::Number, "diameter", between(0, 1, true), "0.1",
       "abort (exit 4) when an overlap exceeds this fraction of the smaller diameter",
       [](S& s, const V& v) { s.relax.abortOverlap = num(v); }},
      {"relax.abort_ke_rising_checks", KeyType::Integer, "-", between(2, 1e9, false),
       "max(50, checks in 2 pi/omega_1)",
       "abort when E_kin rises at this many consecutive checks after the ramp",
       [](S& s, const V& v) { s.relax.abortKeRisingChecks = integer(v); }},
  };
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeys() {
  static const std::vector<ScenarioKey> keys = makeKeys();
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
  }
  return "a value";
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
