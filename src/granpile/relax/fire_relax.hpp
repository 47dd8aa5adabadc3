#pragma once
/// FireRelaxer: FIRE 2.0 energy minimisation (Guenole et al., Comput. Mater. Sci. 175, 109584
/// (2020)) of the elastic energy under full gravity, with the semi-implicit Euler integrator.
/// Its velocities are fictitious: only the force residual says the state is static. With
/// friction the contacts' springs follow the path FIRE takes: they move by the grains' actual
/// displacements between two force evaluations.

#include "granpile/relax/relaxer.hpp"

namespace granpile {

class FireRelaxer final : public SteppedRelaxer {
 public:
  FireRelaxer(World world, RelaxSettings settings);

  void advance(long steps) override;
  StateCheck check() override;
  RelaxState state() const override;
  void restore(const RelaxState& state) override;

 private:
  std::string review(StateCheck& check) override;
  bool calm(const StateCheck&) const override { return true; }
  void fireStep();
  // The half step back and the stop after an uphill step (P <= 0).
  void stepBack();
  // x += dt v and theta += dt omega, noted in moved_ and turned_.
  void moveBy(double dt);

  ContactLaw elasticLaw_;     // the law without its dashpot: FIRE minimises the elastic energy
  Friction elasticFriction_;  // and friction without the tangential dashpot
  // With friction: each grain's displacement and turn since the last force evaluation, which
  // move the contacts' springs there.
  std::vector<Vec2> moved_;
  std::vector<double> turned_;
  std::vector<Vec2> acceleration_;
  std::vector<double> angularAcceleration_;  // polygons
  FireParameters fire_;
};

}  // namespace granpile
