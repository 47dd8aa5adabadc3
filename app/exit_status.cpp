#include "exit_status.hpp"

#include <atomic>
#include <csignal>

namespace granpile {
namespace {

std::atomic<int> gSignal{0};

extern "C" void onSignal(int signal) {
  gSignal.store(signal);
}

}  // namespace

void catchStopSignals() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

int stopSignal() {
  return gSignal.load();
}

}  // namespace granpile
