#include "granpile/core/thread_environment.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <string_view>

namespace granpile {
namespace {
bool isValidThreadList(std::string_view text) {
  while (true) {
    const std::size_t comma = text.find(',');
    const std::string_view level = text.substr(0, comma);
    if (level.empty() || level.size() > 4 ||
        level.find_first_not_of("0123456789") != std::string_view::npos) {
      return false;
    }
    const long threads = std::strtol(std::string(level).c_str(), nullptr, 10);
    if (threads < 1 || threads > kMaxThreadsPerLevel) return false;
    if (comma == std::string_view::npos) return true;
    text.remove_prefix(comma + 1);
  }
}
}  // namespace

std::string dropInvalidThreadCount() {
  const char* value = std::getenv("OMP_NUM_THREADS");
  if (value == nullptr || isValidThreadList(value)) return {};
  const std::string message = fmt::format(
      "OMP_NUM_THREADS=\"{}\" is not a whole number of threads from 1 to {} (or a comma-separated "
      "list of them): ignored, all cores are used (--threads N sets the count)",
      value, kMaxThreadsPerLevel);
  unsetenv("OMP_NUM_THREADS");
  return message;
}

}  // namespace granpile
