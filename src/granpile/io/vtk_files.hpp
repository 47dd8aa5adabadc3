#pragma once
/// VTK XML unstructured grids (.vtu) for ParaView: formatting only, no physics.
///
/// Coordinates are written as (x, z, 0), so the pile stands upright in ParaView's default view
/// (its y axis is granpile's z). Tensors are written as 9 components in that frame.

#include <span>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/analysis/pile_analysis.hpp"
#include "granpile/contact/contact.hpp"
#include "granpile/io/text_stream.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// particles.vtu: one point and one vertex cell per particle, with id, layer, fixed, diameter,
/// velocity, angle, omega, the stress tensor S, S_max, S_min and phi_deg as point data.
void writeParticlesVtu(TextStream& out, const ParticleStore& particles,
                       const PileAnalysis& analysis);

/// polygons.vtu: every polygon as a VTK polygon cell at its placed vertices, with the same
/// per-particle arrays as cell data (polygon systems only).
void writePolygonsVtu(TextStream& out, const ParticleStore& particles,
                      const PileAnalysis& analysis);

/// contacts.vtu: the particle centres as points and one line cell per closed contact, with the
/// normal force fn and the overlap as cell data.
void writeContactsVtu(TextStream& out, const ParticleStore& particles,
                      std::span<const Contact> contacts);

/// fields.vti: the grid as VTK image data (x, z, 0 as in the .vtu files) with point data
/// `density`, `packing`, `stress` (S = sigma `stressScale`, 9 components as particles.vtu's),
/// `Smax`, `Smin`, `phi_deg`, `fabric` (9 components), `support` and `balance` (3 components).
void writeFieldsVti(TextStream& out, const CgFields& fields, double stressScale);

}  // namespace granpile
