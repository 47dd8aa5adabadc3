#pragma once
/// Checkpoint files: the scenario plus the simulation's evolving state, enough to continue a
/// run bit for bit.
///
/// Layout (little-endian): 8-byte magic "GRANPCK1", uint32 format version, uint64 payload
/// length, uint64 FNV-1a checksum of the payload, then the payload. A file with another magic,
/// another version, a wrong length (truncated) or a wrong checksum (corrupt) is refused with an
/// InputError that says which; nothing of it is loaded. Written atomically.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "granpile/particles/particle_store.hpp"
#include "granpile/relax/relax_state.hpp"

namespace granpile {

/// The checkpoint format this granpile reads and writes.
inline constexpr std::uint32_t kCheckpointVersion = 8;  // 8: contact springs (friction)

/// What a checkpoint holds.
struct Checkpoint {
  std::string scenarioSource;          ///< the scenario's name in messages (its path)
  std::string scenarioText;            ///< the scenario file's text
  std::vector<std::string> overrides;  ///< --set overrides, in order
  RelaxState state;                    ///< the evolving state
  /// pileFingerprint of the pile the state belongs to; 0: not recorded.
  std::uint64_t pile = 0;
};

/// A digest of a pile's grains (their number, sizes, masses, shapes, layers and which are fixed):
/// a resumed run checks that its scenario plans the pile its checkpoint's state belongs to.
std::uint64_t pileFingerprint(const ParticleStore& particles);

/// Writes `checkpoint` to `path` atomically.
void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Reads and verifies a checkpoint; throws InputError naming the file and the problem.
Checkpoint readCheckpoint(const std::filesystem::path& path);

}  // namespace granpile
