#include "granpile/relax/relaxer.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace granpile {

RelaxResult SteppedRelaxer::relax(const CheckCallback& onCheck) {
  RelaxResult result;
  while (true) {
    // To the next multiple of checkEvery, or to maxSteps.
    advance(std::max(1L, std::min(settings_.checkEvery - step_ % settings_.checkEvery,
                                  settings_.maxSteps - step_)));
    const bool last = step_ >= settings_.maxSteps;
    result.last = check();
    result.reason = review(result.last);
    if (!result.reason.empty()) {
      result.ending = RelaxEnding::Aborted;
      if (onCheck) onCheck(result.last);
      return result;
    }
    if (onCheck && !onCheck(result.last)) {
      result.ending = RelaxEnding::Stopped;
      return result;
    }
    const StateCheck& c = result.last;
    if (c.rampDone && calm(c) && c.maxResidual < settings_.residual &&
        c.maxTorqueResidual < settings_.residual) {
      result.ending = RelaxEnding::Static;
      return result;
    }
    if (last) {
      result.ending = RelaxEnding::StepLimit;
      return result;
    }
    if (c.time >= settings_.maxTime) {
      result.ending = RelaxEnding::TimeLimit;
      return result;
    }
  }
}

// A pile that over abortStagnantChecks checks has neither halved its least residual nor lost
// energy is not getting closer to static (a target below the method's round-off, a motion that
// no longer dissipates): the run stops with the reason instead of running to the step limit.
std::string SteppedRelaxer::stagnation(const StateCheck& c) {
  if (!c.rampDone) return {};
  const long checks = progress_.since(c.maxResidual, c.kineticEnergy + c.potentialEnergy,
                                      c.potentialEnergy, c.step) /
                      settings_.checkEvery;
  if (checks < settings_.abortStagnantChecks) return {};
  return fmt::format(
      "step {}: the pile is not getting closer to static: its energy has stopped falling and its "
      "residual has stayed above {:.3g} of a weight (relax.residual = {:.3g}) for {} checks "
      "(relax.abort_stagnant_checks)",
      c.step, 0.5 * progress_.residual.least, settings_.residual, checks);
}

}  // namespace granpile
