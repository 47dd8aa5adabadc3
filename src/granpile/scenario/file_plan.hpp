#pragma once
/// A scenario whose grains come from a file (pile.builder = "file"): its keys checked against
/// each other, the file's path, and what the grains tell the derived parameters.

#include "granpile/particles/particle_store.hpp"
#include "granpile/scenario/file_builder.hpp"
#include "granpile/scenario/plan_checker.hpp"
#include "granpile/scenario/scenario_spec.hpp"

namespace granpile {

/// What the derived parameters scale with: the lattice's, or the grains' of a file.
struct PileMeasure {
  int layers = 2;             ///< H: layers of the lattice; of a file, its height in layers
  double mass = 0.0;          ///< kg: the lattice grain's; of a file, the lightest mobile grain's
  double lightestMass = 0.0;  ///< kg, the lightest mobile grain's
};

/// Fails through `check` for keys that do not fit pile.builder (the lattice's keys with a file,
/// pile.file without one, a file without a given stiffness).
void checkBuilderKeys(const ScenarioSpec& spec, const PlanChecker& check);

/// How the grains of a "file" scenario become particles: the path relative to the scenario
/// file's folder, the material and the shape.
GrainsFileSpec grainsFileSpec(const ScenarioSpec& spec);

/// The grains' measures: the height of a triangular packing from the lowest to the highest
/// centre, in layers of sqrt(3)/2 d0, and the lightest mobile grain. Throws InputError when no
/// grain is mobile.
PileMeasure grainsMeasure(const ParticleStore& grains, double d0, const std::string& file);

/// The mean diameter of the grains, m.
double meanDiameter(const ParticleStore& grains);

}  // namespace granpile
