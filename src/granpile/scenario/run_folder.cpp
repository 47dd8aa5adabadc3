#include "granpile/scenario/run_folder.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <numbers>

#include "granpile/analysis/pile_analysis.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/io/csv_columns.hpp"
#include "granpile/io/input_file.hpp"

namespace granpile {
namespace {

struct Material {
  double density = 0.0, thickness = 0.0, diameter = 0.0, gravity = 0.0;
  std::vector<ConvexPolygon> shapes;
};

Material materialOf(const std::filesystem::path& file) {
  try {
    const nlohmann::json s = nlohmann::json::parse(readInputFile(file, "summary.json"));
    const nlohmann::json& pile = s.at("scenario").at("pile");
    Material m;
    m.diameter = pile.at("d0").get<double>();
    m.density = pile.at("density").get<double>();
    m.thickness = pile.at("thickness").is_null() ? m.diameter : pile.at("thickness").get<double>();
    m.gravity = s.at("scenario").at("gravity").at("g").get<double>();
    for (const nlohmann::json& shape : s.at("shapes")) {
      std::vector<Vec2> vertices;
      for (const nlohmann::json& v : shape.at("vertices")) {
        vertices.push_back({v.at(0).get<double>(), v.at(1).get<double>()});
      }
      m.shapes.push_back(ConvexPolygon::fromVertices(vertices));
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a granpile summary.json ({})", file.string(), e.what()));
  }
}

ParticleStore particlesOf(const CsvColumns& t, const Material& m) {
  ParticleStore p;
  p.shapes = m.shapes;
  const std::vector<double> x = t.column("x"), z = t.column("z"), d = t.column("diameter"),
                            fixed = t.column("fixed"), layer = t.column("layer"),
                            shape = t.column("shape"), angle = t.column("angle"),
                            vx = t.column("vx"), vz = t.column("vz"), omega = t.column("omega");
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const bool isFixed = fixed[k] != 0.0;
    const auto layerIndex = static_cast<std::int32_t>(layer[k]);
    if (shape[k] >= 0.0) {
      const auto s = static_cast<std::size_t>(shape[k]);
      if (s >= p.shapes.size()) {
        throw InputError(fmt::format("{}: shape {} is not among the summary's {} shapes",
                                     t.where(k), s, p.shapes.size()));
      }
      p.addPolygon({x[k], z[k]}, angle[k], static_cast<std::uint32_t>(s),
                   m.density * p.shapes[s].area() * m.thickness, isFixed, layerIndex);
    } else {
      const double mass = m.density * std::numbers::pi / 4.0 * d[k] * d[k] * m.thickness;
      p.add({x[k], z[k]}, 0.5 * d[k], mass, isFixed, layerIndex);
      p.angle.back() = angle[k];
    }
    p.velocity.back() = {vx[k], vz[k]};
    p.angularVelocity.back() = omega[k];
  }
  return p;
}

std::vector<Contact> contactsOf(const CsvColumns& t, std::size_t particles) {
  std::vector<Contact> out;
  const std::vector<double> i = t.column("i"), j = t.column("j"), cx = t.column("cx"),
                            cz = t.column("cz"), nx = t.column("nx"), nz = t.column("nz"),
                            overlap = t.column("overlap"), fn = t.column("fn"),
                            area = t.column("area"), ft = t.column("ft"), slip = t.column("slip");
  for (std::size_t k = 0; k < t.rows(); ++k) {
    if (i[k] < 0.0 || j[k] < 0.0 || i[k] >= static_cast<double>(particles) ||
        j[k] >= static_cast<double>(particles)) {
      throw InputError(
          fmt::format("{}: contact {}-{} names a particle that is not in "
                      "particles.csv",
                      t.where(k), i[k], j[k]));
    }
    Contact c{static_cast<std::uint32_t>(i[k]),
              static_cast<std::uint32_t>(j[k]),
              {cx[k], cz[k]},
              {nx[k], nz[k]},
              overlap[k],
              fn[k],
              area[k]};
    c.tangentialForce = ft[k];
    c.slip = slip[k] != 0.0;
    out.push_back(c);
  }
  return out;
}

}  // namespace

RunFolderState readRunFolder(const std::filesystem::path& dir) {
  const Material m = materialOf(dir / "summary.json");
  RunFolderState s;
  s.particles =
      particlesOf(readCsvColumns(dir / "particles.csv", "particles.csv",
                                 {"id", "layer", "fixed", "x", "z", "angle", "shape", "diameter"}),
                  m);
  s.contacts = contactsOf(readCsvColumns(dir / "contacts.csv", "contacts.csv",
                                         {"i", "j", "cx", "cz", "nx", "nz", "fn", "ft"}),
                          s.particles.size());
  s.gravity = m.gravity;
  s.diameter = m.diameter;
  const PileFrame frame = pileFrame(s.particles, m.diameter, m.gravity > 0.0 ? m.gravity : 9.80665);
  s.mobileWeight = frame.mobileWeight;
  s.width = frame.width;
  return s;
}

}  // namespace granpile
