#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace granpile {

ProgressReporter::ProgressReporter(const RelaxSettings& settings, std::FILE* out,
                                   double everySeconds, long firstStep)
    : settings_(settings),
      out_(out),
      terminal_(::isatty(::fileno(out)) != 0),
      every_(everySeconds >= 0.0 ? everySeconds
             : terminal_         ? 0.2
                                 : 30.0),
      // FIRE and Newton have no ramp; a run resumed after its ramp ended has none to report.
      rampRising_(static_cast<double>(firstStep) * settings.dt < settings.md.rampTime),
      start_(std::chrono::steady_clock::now()),
      lastPrint_(start_) {}

// Both stop measures decay about exponentially once gravity is on: extrapolate each from the
// last two checks and take the later finish, converted to seconds by the wall rate so far.
double ProgressReporter::estimateSecondsLeft(const StateCheck& c) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double secondsPerStep = c.step > 0 ? elapsed / static_cast<double>(c.step) : 0.0;
  if (!c.rampDone) {
    const double rampSteps = (settings_.md.rampTime - c.time) / settings_.dt;
    return std::max(0.0, rampSteps) * secondsPerStep;
  }
  const auto stepsLeft = [&](double now, double before, double threshold) {
    if (now <= threshold) return 0.0;
    const double rate = std::log(before / now) / static_cast<double>(c.step - previous_.step);
    return rate > 0.0 ? std::log(now / threshold) / rate : NAN;
  };
  const double steps = std::max(stepsLeft(c.maxResidual, previous_.maxResidual, settings_.residual),
                                stepsLeft(c.keOverPe, previous_.keOverPe, settings_.md.keOverPe));
  return steps * secondsPerStep;
}

// Newton's iterations converge quadratically at the end and not before, so they get no estimate
// of the time left; its smaller piles say which pile they are.
std::string ProgressReporter::progressText(const StateCheck& c, int smallerPile) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (settings_.method == RelaxMethod::Newton) {
    return fmt::format("{}Newton iteration {:>4}  residual = {:.2e}  {:.1f} s",
                       smallerPile > 0 ? fmt::format("smaller pile L = {}: ", smallerPile) : "",
                       c.step, c.maxResidual, elapsed);
  }
  const double left = estimateSecondsLeft(c);
  const std::string eta = std::isfinite(left) ? fmt::format("~{:.1f} s left", left) : "settling";
  const std::string damping =
      settings_.md.adaptiveDamping ? fmt::format("  gamma = {:.3g} 1/s", c.globalDamping) : "";
  return fmt::format("step {:>9}  t = {:.4e} s  KE/PE = {:.2e}  residual = {:.2e}{}  {}", c.step,
                     c.time, c.keOverPe, c.maxResidual, damping, eta);
}

void ProgressReporter::onCheck(const StateCheck& c, int smallerPile) {
  if (rampRising_ && c.rampDone) {
    rampRising_ = false;
    if (!terminal_) phase(fmt::format("gravity at full strength after {} steps", c.step));
  }
  const auto now = std::chrono::steady_clock::now();
  // MD's estimate needs two checks; a Newton iteration is worth a line from the first.
  const bool ready = previous_.step > 0 || settings_.method == RelaxMethod::Newton;
  if (ready && now - lastPrint_ >= every_) {
    lastPrint_ = now;
    if (terminal_) {
      fmt::print(out_, "\r  {}   ", progressText(c, smallerPile));
      liveLine_ = true;
    } else {
      fmt::print(out_, "granpile:   {}\n", progressText(c, smallerPile));
    }
    std::fflush(out_);
  }
  previous_ = c;
}

void ProgressReporter::finish() {
  if (liveLine_) fmt::print(out_, "\n");
  liveLine_ = false;
}

void ProgressReporter::phase(const std::string& message) {
  finish();
  fmt::print(out_, "granpile: {}\n", printable(message));
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      out += fmt::format("\\x{:02x}", byte);
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace granpile
