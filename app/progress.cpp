#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace granpile {

ProgressReporter::ProgressReporter(const RelaxSettings& settings, std::FILE* out)
    : settings_(settings),
      out_(out),
      terminal_(::isatty(::fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      lastPrint_(start_) {}

// Both stop measures decay about exponentially once gravity is on: extrapolate each from the
// last two checks and take the later finish, converted to seconds by the wall rate so far.
double ProgressReporter::estimateSecondsLeft(const StateCheck& c) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double secondsPerStep = c.step > 0 ? elapsed / static_cast<double>(c.step) : 0.0;
  if (!c.rampDone) {
    const double rampSteps = (settings_.rampTime - c.time) / settings_.dt;
    return std::max(0.0, rampSteps) * secondsPerStep;
  }
  const auto stepsLeft = [&](double now, double before, double threshold) {
    if (now <= threshold) return 0.0;
    const double rate = std::log(before / now) / static_cast<double>(c.step - previous_.step);
    return rate > 0.0 ? std::log(now / threshold) / rate : NAN;
  };
  const double steps = std::max(stepsLeft(c.maxResidual, previous_.maxResidual, settings_.residual),
                                stepsLeft(c.keOverPe, previous_.keOverPe, settings_.keOverPe));
  return steps * secondsPerStep;
}

void ProgressReporter::onCheck(const StateCheck& c) {
  if (c.rampDone && !rampReported_) {
    rampReported_ = true;  // FIRE and Newton have no ramp: full gravity from the start
    if (settings_.rampTime > 0.0 && !terminal_) {
      phase(fmt::format("gravity at full strength after {} steps", c.step));
    }
  }
  const auto now = std::chrono::steady_clock::now();
  if (terminal_ && now - lastPrint_ > std::chrono::milliseconds(200) && previous_.step > 0) {
    lastPrint_ = now;
    const double left = estimateSecondsLeft(c);
    const std::string eta = std::isfinite(left) ? fmt::format("~{:.1f} s left", left) : "settling";
    fmt::print(out_, "\r  step {:>9}  t = {:.4e} s  KE/PE = {:.2e}  residual = {:.2e}  {}   ",
               c.step, c.time, c.keOverPe, c.maxResidual, eta);
    std::fflush(out_);
    liveLine_ = true;
  }
  previous_ = c;
}

void ProgressReporter::finish() {
  if (liveLine_) fmt::print(out_, "\n");
  liveLine_ = false;
}

void ProgressReporter::phase(const std::string& message) {
  finish();
  fmt::print(out_, "granpile: {}\n", message);
}

}  // namespace granpile
