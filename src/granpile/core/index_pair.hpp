#pragma once

#include <cstdint>

namespace granpile {

/// Two particle indices with i < j: one entry of a half neighbour list.
struct IndexPair {
  std::uint32_t i = 0;  ///< lower index
  std::uint32_t j = 0;  ///< higher index
  bool operator==(const IndexPair&) const = default;
};

}  // namespace granpile
