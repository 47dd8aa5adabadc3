#include "granpile/relax/simulation.hpp"

#include <stdexcept>

#include "granpile/relax/fire_relax.hpp"
#include "granpile/relax/md_relax.hpp"

namespace granpile {
namespace {
std::unique_ptr<Relaxer> makeRelaxer(World world, RelaxSettings settings, NewtonStart start) {
  switch (settings.method) {
    case RelaxMethod::Md:
      return std::make_unique<MdRelaxer>(std::move(world), std::move(settings));
    case RelaxMethod::Fire:
      return std::make_unique<FireRelaxer>(std::move(world), std::move(settings));
    case RelaxMethod::Newton:
      return std::make_unique<NewtonRelaxer>(std::move(world), std::move(settings),
                                             std::move(start));
  }
  throw std::logic_error("unknown relaxation method");
}
}  // namespace

Simulation::Simulation(World world, RelaxSettings settings, NewtonStart start)
    : relaxer_(makeRelaxer(std::move(world), std::move(settings), std::move(start))) {}

void Simulation::advance(long steps) {
  auto* stepped = dynamic_cast<SteppedRelaxer*>(relaxer_.get());
  if (stepped == nullptr) throw std::logic_error("Newton's method takes no time steps");
  stepped->advance(steps);
}

}  // namespace granpile
