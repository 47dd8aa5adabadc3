#pragma once
/// The CSV files of a run (docs/outputs.md): formatting only, no physics.

#include <span>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/analysis/ensemble_profile.hpp"
#include "granpile/analysis/pile_analysis.hpp"
#include "granpile/contact/contact.hpp"
#include "granpile/io/text_stream.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// particles.csv: id,layer,fixed,x,z,angle,vx,vz,Sxx,Szz,Sxz,Szx,omega,shape,diameter,volume.
void writeParticlesCsv(TextStream& out, const ParticleStore& particles,
                       const PileAnalysis& analysis);

/// contacts.csv: i,j,cx,cz,nx,nz,overlap,fn,area.
void writeContactsCsv(TextStream& out, std::span<const Contact> contacts);

/// rows.csv: row,index,x,X,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,angle, one line per particle.
void writeRowsCsv(TextStream& out, const ParticleStore& particles, const PileAnalysis& analysis);

/// ensemble_rows.csv: row,index,X (the mean), then for each of Sxx, Szz, Sxz, Szx, Smax, Smin, phi
/// its _mean, _sd and _se, one line per grain.
void writeEnsembleRowsCsv(TextStream& out, const EnsembleProfile& profile);

/// fields.csv: one row per grid point, row by row from the lowest: x, z (m), density (kg/m^2),
/// packing, the stress as S = sigma `stressScale` (Sxx, Szz, Sxz, Szx, Smax, Smin, phi_deg), the
/// mean fabric (Fxx, Fzz, Fxz), the support bx, bz and the momentum-balance residual (N/m^2).
void writeFieldsCsv(TextStream& out, const CgFields& fields, double stressScale);

}  // namespace granpile
