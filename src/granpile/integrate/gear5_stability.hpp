#pragma once
/// The stability of Gear5 on the damped oscillator x'' = -omega^2 x - b x', the test equation
/// of a pile's stiffest contact mode with its dashpot and the global damping.
///
/// One step of the predictor-corrector on it is a linear map of the six scaled derivatives,
/// A = (I + c g^T) P (P the Pascal predictor, c the corrector coefficients, g the acceleration's
/// weights: -(omega dt)^2/2 on r0, -(b dt)/2 on r1, -1 on r2). Its spectral radius says how an
/// error grows per step. Undamped, it is slightly above 1 (kGearStabilityLimit bounds that);
/// a dashpot lowers it, until at b dt of about 0.16 it rises above 1 again: a strong dashpot
/// makes the scheme unstable although it damps the motion it models.

namespace granpile {

/// The spectral radius of one Gear5 step on x'' = -omega^2 x - b x', with omegaDt = omega dt and
/// dampingDt = b dt.
double gearSpectralRadius(double omegaDt, double dampingDt);

/// Whether a step dt is stable for that oscillator: omega dt within kGearStabilityLimit, and the
/// damping adding no growth to the undamped scheme's.
bool gearStepIsStable(double omega, double damping, double dt);

/// The largest stable step up to `upTo` (gearStepIsStable), by bisection.
double largestStableGearStep(double omega, double damping, double upTo);

}  // namespace granpile
