#include "granpile/io/vtk_files.hpp"

#include <fmt/format.h>

#include <iterator>
#include <vector>

#include "granpile/contact/pair_forces.hpp"

namespace granpile {
namespace {

using Out = std::back_insert_iterator<std::string>;

void header(TextStream& out, std::size_t points, std::size_t cells) {
  const Out it = out.it();
  fmt::format_to(it,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 points, cells);
}

void footer(TextStream& out) {
  const Out it = out.it();
  fmt::format_to(it, "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
}

// One DataArray; `value(i, out)` appends the components of entry i.
template <class Fn>
void dataArray(TextStream& out, std::string_view type, std::string_view name, int components,
               std::size_t count, Fn value) {
  const Out it = out.it();
  fmt::format_to(it,
                 "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                 type, name, components);
  for (std::size_t i = 0; i < count; ++i) {
    value(i, it);
    fmt::format_to(it, "\n");
    out.pass();
  }
  fmt::format_to(it, "</DataArray>\n");
}

void centres(TextStream& out, const ParticleStore& p) {
  const Out it = out.it();
  fmt::format_to(it, "<Points>\n");
  dataArray(out, "Float64", "Points", 3, p.size(), [&](std::size_t i, Out o) {
    fmt::format_to(o, "{} {} 0", p.position[i].x, p.position[i].z);
  });
  fmt::format_to(it, "</Points>\n");
}

// Cells whose connectivity is given by `nodes(c, out)`, all of one VTK type.
template <class Fn>
void cells(TextStream& out, std::size_t count, int nodesPerCell, int vtkType, Fn nodes) {
  const Out it = out.it();
  fmt::format_to(it, "<Cells>\n");
  dataArray(out, "Int64", "connectivity", 1, count, nodes);
  dataArray(out, "Int64", "offsets", 1, count,
            [&](std::size_t c, Out o) { fmt::format_to(o, "{}", (c + 1) * nodesPerCell); });
  dataArray(out, "UInt8", "types", 1, count,
            [&](std::size_t, Out o) { fmt::format_to(o, "{}", vtkType); });
  fmt::format_to(it, "</Cells>\n");
}

constexpr int kVtkVertex = 1;
constexpr int kVtkLine = 3;
constexpr int kVtkPolygon = 7;

// The per-particle arrays shared by particles.vtu (point data) and polygons.vtu (cell data).
void particleFields(TextStream& out, const ParticleStore& p, const PileAnalysis& a, std::size_t n) {
  dataArray(out, "Float64", "angle", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.angle[i]); });
  dataArray(out, "Float64", "omega", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.angularVelocity[i]); });
  dataArray(out, "Float64", "stress", 9, n, [&](std::size_t i, Out o) {
    const Stress2& s = a.stress[i];
    fmt::format_to(o, "{} {} 0 {} {} 0 0 0 0", s.xx, s.xz, s.zx, s.zz);
  });
  dataArray(out, "Float64", "Smax", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", a.principal[i].max); });
  dataArray(out, "Float64", "Smin", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", a.principal[i].min); });
  dataArray(out, "Float64", "phi_deg", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", a.principal[i].phiDeg); });
}

}  // namespace

void writeParticlesVtu(TextStream& out, const ParticleStore& p, const PileAnalysis& a) {
  const Out it = out.it();
  const std::size_t n = p.size();
  header(out, n, n);
  centres(out, p);
  cells(out, n, 1, kVtkVertex, [](std::size_t i, Out o) { fmt::format_to(o, "{}", i); });
  fmt::format_to(it, "<PointData Scalars=\"diameter\" Vectors=\"velocity\" Tensors=\"stress\">\n");
  dataArray(out, "Int64", "id", 1, n, [](std::size_t i, Out o) { fmt::format_to(o, "{}", i); });
  dataArray(out, "Int32", "layer", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.layer[i]); });
  dataArray(out, "UInt8", "fixed", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.isFixed(i) ? 1 : 0); });
  dataArray(out, "Float64", "diameter", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", 2.0 * p.radius[i]); });
  dataArray(out, "Float64", "velocity", 3, n, [&](std::size_t i, Out o) {
    fmt::format_to(o, "{} {} 0", p.velocity[i].x, p.velocity[i].z);
  });
  particleFields(out, p, a, n);
  fmt::format_to(it, "</PointData>\n");
  footer(out);
}

void writePolygonsVtu(TextStream& out, const ParticleStore& p, const PileAnalysis& a) {
  const Out it = out.it();
  PlacedPolygons placed;
  placePolygons(p, placed);
  std::vector<std::size_t> offsets;  // end of each polygon's vertices in the point list
  for (std::size_t i = 0; i < p.size(); ++i) {
    offsets.push_back((offsets.empty() ? 0 : offsets.back()) + p.polygonOf(i).size());
  }
  header(out, offsets.empty() ? 0 : offsets.back(), p.size());
  fmt::format_to(it, "<Points>\n");
  dataArray(out, "Float64", "Points", 3, p.size(), [&](std::size_t i, Out o) {
    for (const Vec2 v : placed.of(p, i)) fmt::format_to(o, "{} {} 0 ", v.x, v.z);
  });
  fmt::format_to(it, "</Points>\n<Cells>\n");
  dataArray(out, "Int64", "connectivity", 1, p.size(), [&](std::size_t i, Out o) {
    for (std::size_t k = i == 0 ? 0 : offsets[i - 1]; k < offsets[i]; ++k)
      fmt::format_to(o, "{} ", k);
  });
  dataArray(out, "Int64", "offsets", 1, p.size(),
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", offsets[i]); });
  dataArray(out, "UInt8", "types", 1, p.size(),
            [&](std::size_t, Out o) { fmt::format_to(o, "{}", kVtkPolygon); });
  fmt::format_to(it, "</Cells>\n<CellData Scalars=\"Smax\" Tensors=\"stress\">\n");
  dataArray(out, "Int64", "id", 1, p.size(),
            [](std::size_t i, Out o) { fmt::format_to(o, "{}", i); });
  dataArray(out, "Int32", "layer", 1, p.size(),
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.layer[i]); });
  dataArray(out, "UInt8", "fixed", 1, p.size(),
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", p.isFixed(i) ? 1 : 0); });
  particleFields(out, p, a, p.size());
  fmt::format_to(it, "</CellData>\n");
  footer(out);
}

void writeContactsVtu(TextStream& out, const ParticleStore& p, std::span<const Contact> contacts) {
  const Out it = out.it();
  const std::size_t m = contacts.size();
  header(out, p.size(), m);
  centres(out, p);
  cells(out, m, 2, kVtkLine,
        [&](std::size_t c, Out o) { fmt::format_to(o, "{} {}", contacts[c].i, contacts[c].j); });
  fmt::format_to(it, "<CellData Scalars=\"fn\">\n");
  dataArray(out, "Float64", "fn", 1, m,
            [&](std::size_t c, Out o) { fmt::format_to(o, "{}", contacts[c].normalForce); });
  dataArray(out, "Float64", "overlap", 1, m,
            [&](std::size_t c, Out o) { fmt::format_to(o, "{}", contacts[c].overlap); });
  dataArray(out, "Float64", "ft", 1, m,
            [&](std::size_t c, Out o) { fmt::format_to(o, "{}", contacts[c].tangentialForce); });
  dataArray(out, "UInt8", "slip", 1, m,
            [&](std::size_t c, Out o) { fmt::format_to(o, "{}", contacts[c].slip ? 1 : 0); });
  fmt::format_to(it, "</CellData>\n");
  footer(out);
}

void writeFieldsVti(TextStream& out, const CgFields& f, double k) {
  const Out it = out.it();
  const CgGrid& g = f.grid;
  const auto n = static_cast<std::size_t>(g.size());
  fmt::format_to(it,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                 "<ImageData WholeExtent=\"0 {0} 0 {1} 0 0\" Origin=\"{2} {3} 0\" "
                 "Spacing=\"{4} {4} 1\">\n<Piece Extent=\"0 {0} 0 {1} 0 0\">\n"
                 "<PointData Scalars=\"density\">\n",
                 g.nx - 1, g.nz - 1, g.origin.x, g.origin.z, g.spacing);
  dataArray(out, "Float64", "density", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", f.density[i]); });
  dataArray(out, "Float64", "packing", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", f.packing[i]); });
  dataArray(out, "Float64", "stress", 9, n, [&](std::size_t i, Out o) {
    const Stress2& s = f.stress[i];
    fmt::format_to(o, "{} {} 0 {} {} 0 0 0 0", k * s.xx, k * s.xz, k * s.zx, k * s.zz);
  });
  const auto principal = [&](std::size_t i) {
    const Stress2& s = f.stress[i];
    return principalAxes({k * s.xx, k * s.zz, k * s.xz, k * s.zx});
  };
  dataArray(out, "Float64", "Smax", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", principal(i).max); });
  dataArray(out, "Float64", "Smin", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", principal(i).min); });
  dataArray(out, "Float64", "phi_deg", 1, n,
            [&](std::size_t i, Out o) { fmt::format_to(o, "{}", principal(i).phiDeg); });
  dataArray(out, "Float64", "fabric", 9, n, [&](std::size_t i, Out o) {
    const Tensor2& F = f.fabric[i];
    fmt::format_to(o, "{} {} 0 {} {} 0 0 0 0", F.xx, F.xz, F.xz, F.zz);
  });
  dataArray(out, "Float64", "support", 3, n, [&](std::size_t i, Out o) {
    fmt::format_to(o, "{} {} 0", f.support[i].x, f.support[i].z);
  });
  dataArray(out, "Float64", "balance", 3, n, [&](std::size_t i, Out o) {
    fmt::format_to(o, "{} {} 0", f.balance[i].x, f.balance[i].z);
  });
  fmt::format_to(it, "</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
}

}  // namespace granpile
