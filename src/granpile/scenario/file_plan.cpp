#include "granpile/scenario/file_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granpile/core/errors.hpp"
#include "granpile/scenario/pile_disorder.hpp"

namespace granpile {

void checkBuilderKeys(const ScenarioSpec& s, const PlanChecker& c) {
  const bool file = s.pile.builder == PileBuilder::File;
  if (file && s.pile.file.empty()) {
    c.fail("pile.builder", "= \"file\" needs pile.file, the CSV of the grains");
  }
  if (!file && c.given("pile.file")) {
    c.fail("pile.file", "applies to pile.builder = \"file\" only");
  }
  if (!file) {
    if (s.gravity.g == 0.0) {
      c.fail("gravity.g",
             "= 0 leaves the lattice pile without a load: give g > 0 (a "
             "configuration without gravity is pile.builder = \"file\")");
    }
    return;
  }
  for (const char* key : {"pile.L", "pile.bottom_spacing", "pile.vacancies", "pile.sides",
                          "pile.angle", "disorder.size", "disorder.distribution"}) {
    if (c.given(key)) {
      c.fail(key,
             "applies to the lattice pile (pile.builder = \"lattice\"); a grains file gives "
             "each grain's place, size and shape");
    }
  }
  if (s.gravity.g == 0.0 && s.relax.method == RelaxMethod::Newton) {
    c.fail("relax.method",
           "= \"newton\" needs gravity.g > 0: without a load its minimum is "
           "every grain apart");
  }
  const bool polygons = s.pile.shape == PileShape::Polygon;
  const char* stiffness = polygons ? "contact.modulus" : "contact.stiffness";
  if (!c.given(stiffness)) {
    c.fail("pile.builder",
           fmt::format("= \"file\" needs {}: contact.max_overlap derives it from the weight of "
                       "the lattice pile, which a grains file does not have",
                       stiffness));
  }
}

GrainsFileSpec grainsFileSpec(const ScenarioSpec& spec) {
  std::filesystem::path file = spec.pile.file;
  if (file.is_relative()) file = std::filesystem::path(spec.source).parent_path() / file;
  GrainsFileSpec out;
  out.file = file;
  out.density = spec.pile.density;
  out.thickness = spec.pile.thickness.value_or(spec.pile.diameter);
  if (spec.pile.shape == PileShape::Polygon) out.polygonSize = spec.pile.polygonSize;
  return out;
}

PileMeasure grainsMeasure(const ParticleStore& p, double d0, const std::string& file) {
  PileMeasure m;
  m.lightestMass = std::numeric_limits<double>::infinity();
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (std::size_t i = 0; i < p.size(); ++i) {
    low = std::min(low, p.position[i].z);
    high = std::max(high, p.position[i].z);
    if (!p.isFixed(i)) m.lightestMass = std::min(m.lightestMass, p.mass[i]);
  }
  if (!std::isfinite(m.lightestMass)) {
    throw InputError(fmt::format("{}: every grain is fixed: nothing would move", file));
  }
  m.mass = m.lightestMass;
  const double layerHeight = std::sqrt(3.0) / 2.0 * d0;
  m.layers = 1 + std::max(1, static_cast<int>(std::ceil((high - low) / layerHeight)));
  return m;
}

double meanDiameter(const ParticleStore& p) {
  double sum = 0.0;
  for (const double r : p.radius) sum += 2.0 * r;
  return sum / static_cast<double>(p.size());
}

}  // namespace granpile
