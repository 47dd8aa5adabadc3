#include "granpile/io/csv_tables.hpp"

#include <fmt/format.h>

namespace granpile {

// Numbers are written in fmt's shortest round-trip form: reading them back gives the same
// doubles.

void writeParticlesCsv(TextStream& out, const ParticleStore& p, const PileAnalysis& a) {
  auto it = out.it();
  fmt::format_to(it,
                 "id,layer,fixed,x,z,angle,vx,vz,Sxx,Szz,Sxz,Szx,omega,shape,diameter,volume\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Stress2& s = a.stress[i];
    const long shape = p.isPolygon(i) ? static_cast<long>(p.shapeIndex[i]) : -1;
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, p.layer[i],
                   p.isFixed(i) ? 1 : 0, p.position[i].x, p.position[i].z, p.angle[i],
                   p.velocity[i].x, p.velocity[i].z, s.xx, s.zz, s.xz, s.zx, p.angularVelocity[i],
                   shape, 2.0 * p.radius[i], a.volume[i]);
    out.pass();
  }
}

void writeContactsCsv(TextStream& out, std::span<const Contact> contacts) {
  auto it = out.it();
  fmt::format_to(it, "i,j,cx,cz,nx,nz,overlap,fn,area,ft,slip\n");
  for (const Contact& c : contacts) {
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{}\n", c.i, c.j, c.point.x, c.point.z,
                   c.normal.x, c.normal.z, c.overlap, c.normalForce, c.area, c.tangentialForce,
                   c.slip ? 1 : 0);
    out.pass();
  }
}

void writeRowsCsv(TextStream& out, const ParticleStore& p, const PileAnalysis& a) {
  auto it = out.it();
  fmt::format_to(it, "row,index,x,X,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,angle\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Stress2& s = a.stress[i];
    const PrincipalStress& q = a.principal[i];
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{}\n", p.layer[i], p.site[i],
                   p.position[i].x, a.X[i], s.xx, s.zz, s.xz, s.zx, q.max, q.min, q.phiDeg,
                   p.angle[i]);
    out.pass();
  }
}

void writeEnsembleRowsCsv(TextStream& out, const EnsembleProfile& e) {
  auto it = out.it();
  fmt::format_to(it, "row,index,X");
  for (const char* q : kEnsembleQuantities) fmt::format_to(it, ",{0}_mean,{0}_sd,{0}_se", q);
  fmt::format_to(it, "\n");
  for (std::size_t i = 0; i < e.grains(); ++i) {
    fmt::format_to(it, "{},{},{}", e.layer(i), e.site(i), e.meanX(i));
    for (std::size_t q = 0; q < kEnsembleQuantities.size(); ++q) {
      const EnsembleStat s = e.stat(i, q);
      fmt::format_to(it, ",{},{},{}", s.mean, s.sd, s.se);
    }
    fmt::format_to(it, "\n");
    out.pass();
  }
}

namespace {
Stress2 scaled(const Stress2& s, double k) {
  return {k * s.xx, k * s.zz, k * s.xz, k * s.zx};
}
}  // namespace

void writeFieldsCsv(TextStream& out, const CgFields& f, double stressScale) {
  auto it = out.it();
  fmt::format_to(it,
                 "x,z,density,packing,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,Fxx,Fzz,Fxz,bx,bz,"
                 "balance_x,balance_z\n");
  for (long k = 0; k < f.grid.size(); ++k) {
    const Vec2 x = f.grid.point(k);
    const Stress2 s = scaled(f.stress[k], stressScale);
    const PrincipalStress q = principalAxes(s);
    const Tensor2& F = f.fabric[k];
    fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", x.x, x.z,
                   f.density[k], f.packing[k], s.xx, s.zz, s.xz, s.zx, q.max, q.min, q.phiDeg, F.xx,
                   F.zz, F.xz, f.support[k].x, f.support[k].z, f.balance[k].x, f.balance[k].z);
    out.pass();
  }
}

}  // namespace granpile
