#include "granpile/relax/relaxer.hpp"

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
  }
}

}  // namespace granpile
