#pragma once
/// A configuration of grains from a file (pile.builder = "file"): a two-grain collision, a
/// grain on a floor, or a packing made elsewhere, run like a pile.

#include <filesystem>
#include <optional>
#include <vector>

#include "granpile/io/grains_csv_reader.hpp"
#include "granpile/particles/particle_store.hpp"
#include "granpile/scenario/pile_builder.hpp"

namespace granpile {

/// How the grains of a file become particles.
struct GrainsFileSpec {
  std::filesystem::path file;              ///< the grains file (io/grains_csv_reader.hpp)
  double density = 2500.0;                 ///< kg/m^3
  double thickness = 1.5e-3;               ///< m: a disk's mass is density (pi d^2/4) thickness
  std::optional<PolygonSize> polygonSize;  ///< polygons: which diameter d is; none: disks
};

/// The grains of `spec.file` as particles, particle k the grain with id k; fixed grains are
/// immobile and in layer 0, the others in layer 1. Throws InputError naming the file and line
/// of an id that is repeated or not among 0..N-1, a diameter that is not positive, a polygon
/// without a valid number of sides (or sides on disks), or two fixed grains that overlap.
ParticleStore buildFromGrainsFile(const GrainsFileSpec& spec);

}  // namespace granpile
