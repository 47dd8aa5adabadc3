// Ranks without MPI: this process alone.
#include "ranks.hpp"

namespace granpile {

Ranks::Ranks() = default;
Ranks::~Ranks() = default;

std::string Ranks::broadcast(const std::string& text) const {
  return text;
}

std::vector<std::string> Ranks::gather(const std::string& text) const {
  return {text};
}

}  // namespace granpile
