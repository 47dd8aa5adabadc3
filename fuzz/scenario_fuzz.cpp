// libFuzzer target: any bytes as a scenario file must either be accepted or be refused with an
// InputError; never a crash, a hang, another exception or undefined behaviour.
//   make fuzz (the dev preset builds it), or by hand:
//   build/dev/fuzz/granpile_scenario_fuzz fuzz/corpus -max_total_time=600

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "granpile/core/errors.hpp"
#include "granpile/scenario/run_plan.hpp"
#include "granpile/scenario/scenario_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const granpile::RunPlan plan =
        granpile::resolveRun(granpile::parseScenarioText(text, "fuzz.toml"));
    (void)plan;
  } catch (const granpile::InputError&) {
    // Refused with a message: the expected outcome for most inputs.
  }
  return 0;
}
