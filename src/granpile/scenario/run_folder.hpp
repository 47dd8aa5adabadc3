#pragma once
/// A run folder read back: the final particles and contacts of a run from its particles.csv,
/// contacts.csv and summary.json (docs/outputs.md), for analyses after the run (the fields).

#include <filesystem>
#include <vector>

#include "granpile/contact/contact.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// What a run left.
struct RunFolderState {
  ParticleStore particles;        ///< positions, sizes, shapes, masses; fixed ones immobile
  std::vector<Contact> contacts;  ///< with their forces
  double gravity = 0.0;           ///< m/s^2
  double diameter = 0.0;          ///< d0, m
  double mobileWeight = 0.0;      ///< N: the S scale's m g
  double width = 0.0;             ///< l, m: the S scale's length (the pile's width)
};

/// The state of run folder `dir`. Masses are density x area x thickness, from the scenario echo
/// of its summary.json; polygons take their shapes from it. Throws InputError naming the file
/// and line of anything missing or malformed.
RunFolderState readRunFolder(const std::filesystem::path& dir);

}  // namespace granpile
