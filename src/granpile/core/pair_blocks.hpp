#pragma once
/// A half pair list cut into blocks whose scatters can run two at a time without races.
///
/// Design note: with threads, a half list cannot scatter each pair's force to both particles
/// at once without races, and per-thread force buffers would make the order of the sums, so the
/// rounding, depend on the number of threads. Gathering per particle from a pair-force array
/// avoids both but doubles the memory traffic of the step.
/// Instead: with pairs sorted by i, and particles numbered so that partners are close in index
/// (the pile is numbered layer by layer), cut the particles into blocks at least as long as the
/// largest j - i. Pair k's particles then lie in block(i) or the block after it, so all even
/// blocks can scatter at once, then all odd ones. The blocks depend only on the list, never on
/// the thread count: 1 or N threads add the same numbers in the same order, bit for bit.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "granpile/core/index_pair.hpp"

namespace granpile {

/// Pair-index boundaries of the blocks: block b holds pairs [start[b], start[b+1]).
struct PairBlocks {
  /// The most blocks a list is cut into: enough for the threads of one machine.
  static constexpr std::size_t kMaxBlocks = 64;

  std::vector<std::uint32_t> start;  ///< size blocks + 1
  std::size_t length = 1;  ///< particles per block: block b holds [b length, (b+1) length)

  /// Cuts `pairs` (sorted by i, i < j) over `particleCount` particles; a list that is not so
  /// sorted is one block.
  static PairBlocks of(std::span<const IndexPair> pairs, std::size_t particleCount) {
    std::size_t span = 1;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (pairs[k].j <= pairs[k].i || (k > 0 && pairs[k].i < pairs[k - 1].i)) {
        span = std::max<std::size_t>(1, particleCount);
        break;
      }
      span = std::max<std::size_t>(span, pairs[k].j - pairs[k].i + 1);
    }
    const std::size_t length = std::max(span, (particleCount + kMaxBlocks - 1) / kMaxBlocks);
    PairBlocks blocks;
    blocks.length = length;
    blocks.start.push_back(0);
    std::size_t k = 0;
    for (std::size_t first = length; first < particleCount + length; first += length) {
      while (k < pairs.size() && pairs[k].i < first) ++k;
      blocks.start.push_back(static_cast<std::uint32_t>(k));
    }
    return blocks;
  }
  /// Number of blocks.
  std::size_t count() const { return start.size() - 1; }
};

}  // namespace granpile
