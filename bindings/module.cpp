// `import granpile`: the library driven from Python (pybind11). Scenarios are parsed and checked
// by the same code as the command; a run releases the GIL; a result's arrays are read-only NumPy
// views of the result's own vectors, which they keep alive.

#include <pybind11/eval.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/analysis/ensemble_profile.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "granpile/scenario/scenario_schema.hpp"
#include "scenario_text.hpp"

namespace py = pybind11;

namespace granpile {
namespace {

using Outcome = std::shared_ptr<const RunOutcome>;

// A read-only view of `count` doubles `stride` bytes apart from `first`, owned by `owner`.
py::array view(const double* first, std::size_t count, std::size_t stride,
               const py::object& owner) {
  py::array a(py::dtype::of<double>(), {count}, {stride}, first, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A read-only array that owns a copy of `values` (for quantities the outcome does not store).
template <class T>
py::array copied(std::vector<T> values) {
  py::array_t<T> a(values.size());
  std::copy(values.begin(), values.end(), a.mutable_data());
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::dict particlesOf(const Outcome& o, const py::object& owner) {
  const ParticleStore& p = o->particles;
  const std::size_t n = p.size(), v = sizeof(Vec2), s = sizeof(Stress2);
  py::dict d;
  std::vector<long> id(n);
  std::vector<std::int8_t> fixed(n);
  std::vector<double> diameter(n);
  for (std::size_t i = 0; i < n; ++i) {
    id[i] = static_cast<long>(i);
    fixed[i] = p.isFixed(i) ? 1 : 0;
    diameter[i] = 2.0 * p.radius[i];
  }
  d["id"] = copied(std::move(id));
  d["fixed"] = copied(std::move(fixed));
  d["diameter"] = copied(std::move(diameter));
  d["x"] = view(&p.position[0].x, n, v, owner);
  d["z"] = view(&p.position[0].z, n, v, owner);
  d["vx"] = view(&p.velocity[0].x, n, v, owner);
  d["vz"] = view(&p.velocity[0].z, n, v, owner);
  d["angle"] = view(p.angle.data(), n, sizeof(double), owner);
  d["omega"] = view(p.angularVelocity.data(), n, sizeof(double), owner);
  d["mass"] = view(p.mass.data(), n, sizeof(double), owner);
  const Stress2* stress = o->analysis.stress.data();
  d["Sxx"] = view(&stress->xx, n, s, owner);
  d["Szz"] = view(&stress->zz, n, s, owner);
  d["Sxz"] = view(&stress->xz, n, s, owner);
  d["Szx"] = view(&stress->zx, n, s, owner);
  d["volume"] = view(o->analysis.volume.data(), n, sizeof(double), owner);
  return d;
}

py::dict contactsOf(const Outcome& o, const py::object& owner) {
  const std::vector<Contact>& c = o->contacts;
  const std::size_t n = c.size(), k = sizeof(Contact);
  std::vector<long> i(n), j(n);
  std::vector<std::int8_t> slip(n);
  for (std::size_t m = 0; m < n; ++m) {
    i[m] = c[m].i;
    j[m] = c[m].j;
    slip[m] = c[m].slip ? 1 : 0;
  }
  py::dict d;
  d["i"] = copied(std::move(i));
  d["j"] = copied(std::move(j));
  d["slip"] = copied(std::move(slip));
  if (n == 0) return d;
  d["cx"] = view(&c[0].point.x, n, k, owner);
  d["cz"] = view(&c[0].point.z, n, k, owner);
  d["nx"] = view(&c[0].normal.x, n, k, owner);
  d["nz"] = view(&c[0].normal.z, n, k, owner);
  d["overlap"] = view(&c[0].overlap, n, k, owner);
  d["fn"] = view(&c[0].normalForce, n, k, owner);
  d["ft"] = view(&c[0].tangentialForce, n, k, owner);
  return d;
}

py::dict rowsOf(const Outcome& o, const py::object& owner) {
  const ParticleStore& p = o->particles;
  const std::size_t n = p.size(), q = sizeof(PrincipalStress);
  std::vector<long> row(n), index(n);
  for (std::size_t i = 0; i < n; ++i) {
    row[i] = p.layer[i];
    index[i] = p.site[i];
  }
  py::dict d;
  d["row"] = copied(std::move(row));
  d["index"] = copied(std::move(index));
  d["X"] = view(o->analysis.X.data(), n, sizeof(double), owner);
  const PrincipalStress* principal = o->analysis.principal.data();
  d["Smax"] = view(&principal->max, n, q, owner);
  d["Smin"] = view(&principal->min, n, q, owner);
  d["phi_deg"] = view(&principal->phiDeg, n, q, owner);
  return d;
}

// The scenario key an InputError's message names: the first word after its "where: " that is a
// key ("file.toml:3:5: pile.L must be ...", "<dict>: unknown key 'pile.size'"), or None.
py::object keyNamedIn(const std::string& message) {
  std::string word;
  for (std::size_t k = 0; k <= message.size(); ++k) {
    const char c = k < message.size() ? message[k] : ' ';
    if (c == ' ' || c == '\'' || c == ',') {
      if (findScenarioKey(word) != nullptr) return py::str(word);
      word.clear();
    } else {
      word += c;
    }
  }
  return py::none();
}

// Runs a scenario with the GIL released; `progress` (if any) is called with each check's step,
// time, E_kin/E_pot and residual, holding the GIL, and stops the run by returning False.
Outcome runScenario(const ScenarioSpec& spec, const std::optional<py::function>& progress) {
  RunPlan plan = planRun(spec);
  std::exception_ptr failure;
  const RunHook hook = [&](const StateCheck& c, const Simulation&) {
    if (!progress) return true;
    py::gil_scoped_acquire gil;
    try {
      const py::object answer = (*progress)(
          py::dict(py::arg("step") = c.step, py::arg("time") = c.time,
                   py::arg("ke_over_pe") = c.keOverPe, py::arg("residual") = c.maxResidual));
      return answer.is_none() || answer.cast<bool>();
    } catch (...) {
      failure = std::current_exception();
      return false;
    }
  };
  std::shared_ptr<RunOutcome> out;
  {
    py::gil_scoped_release released;
    out = std::make_shared<RunOutcome>(runPlan(std::move(plan), hook));
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

// The ensemble of `realisations` seeds from `seed` on: each grain's mean, sd and se.
py::dict ensembleOf(const ScenarioSpec& spec, long realisations, long seed) {
  EnsembleProfile profile;
  {
    py::gil_scoped_release released;
    for (long k = 0; k < realisations; ++k) {
      ScenarioSpec one = spec;
      one.disorder.seed = seed + k;
      const RunOutcome o = runPlan(planRun(one));
      std::vector<EnsembleValues> values;
      for (std::size_t i = 0; i < o.particles.size(); ++i) {
        const Stress2& s = o.analysis.stress[i];
        const PrincipalStress& q = o.analysis.principal[i];
        values.push_back({s.xx, s.zz, s.xz, s.zx, q.max, q.min, q.phiDeg});
      }
      profile.add(o.particles.layer, o.particles.site, o.analysis.X, values);
    }
  }
  py::dict d;
  std::vector<long> row(profile.grains()), index(profile.grains());
  std::vector<double> X(profile.grains());
  for (std::size_t i = 0; i < profile.grains(); ++i) {
    row[i] = profile.layer(i);
    index[i] = profile.site(i);
    X[i] = profile.meanX(i);
  }
  d["row"] = copied(std::move(row));
  d["index"] = copied(std::move(index));
  d["X"] = copied(std::move(X));
  for (std::size_t q = 0; q < kEnsembleQuantities.size(); ++q) {
    std::vector<double> mean, sd, se;
    for (std::size_t i = 0; i < profile.grains(); ++i) {
      const EnsembleStat s = profile.stat(i, q);
      mean.push_back(s.mean);
      sd.push_back(s.sd);
      se.push_back(s.se);
    }
    const std::string name = kEnsembleQuantities[q];
    d[(name + "_mean").c_str()] = copied(std::move(mean));
    d[(name + "_sd").c_str()] = copied(std::move(sd));
    d[(name + "_se").c_str()] = copied(std::move(se));
  }
  d["realisations"] = profile.realisations();
  return d;
}

// The coarse-grained fields of a result, as (nz, nx) arrays.
py::dict fieldsOf(const Outcome& o, double width, double grid, const std::string& kernel) {
  const CgKernelKind kind = kernel == "gauss"       ? CgKernelKind::Gauss
                            : kernel == "heaviside" ? CgKernelKind::Heaviside
                            : kernel == "lucy"
                                ? CgKernelKind::Lucy
                                : throw InputError("kernel must be gauss, lucy or heaviside");
  const double d0 = o->plan.pile.diameter;
  const CgKernel k(kind, width * d0);
  const CgGrid g = CgGrid::covering(o->particles, grid * d0, k.cutoff());
  CgFields f;
  {
    py::gil_scoped_release released;
    f = coarseGrain(o->particles, o->contacts, k, g, o->plan.world.gravity);
  }
  const PileFrame frame = pileFrame(o->particles, d0, o->plan.world.referenceGravity());
  const double scale = frame.width / frame.mobileWeight;
  const auto grid2d = [&](auto value) {
    py::array_t<double> a({g.nz, g.nx});
    double* out = a.mutable_data();
    for (long i = 0; i < g.size(); ++i) out[i] = value(static_cast<std::size_t>(i));
    return a;
  };
  py::dict d;
  d["x"] = grid2d([&](std::size_t i) { return g.point(static_cast<long>(i)).x; });
  d["z"] = grid2d([&](std::size_t i) { return g.point(static_cast<long>(i)).z; });
  d["density"] = grid2d([&](std::size_t i) { return f.density[i]; });
  d["packing"] = grid2d([&](std::size_t i) { return f.packing[i]; });
  d["Sxx"] = grid2d([&](std::size_t i) { return scale * f.stress[i].xx; });
  d["Szz"] = grid2d([&](std::size_t i) { return scale * f.stress[i].zz; });
  d["Sxz"] = grid2d([&](std::size_t i) { return scale * f.stress[i].xz; });
  d["Szx"] = grid2d([&](std::size_t i) { return scale * f.stress[i].zx; });
  d["balance_x"] = grid2d([&](std::size_t i) { return f.balance[i].x; });
  d["balance_z"] = grid2d([&](std::size_t i) { return f.balance[i].z; });
  return d;
}

}  // namespace
}  // namespace granpile

PYBIND11_MODULE(_granpile, m) {
  using namespace granpile;
  m.doc() = "granpile: static granular piles in 2D, from Python (docs/python.md)";
  // InputError(message): a ValueError whose `key` is the scenario key the message names (None
  // where it names a file or an option instead).
  py::exec(R"(
class InputError(ValueError):
    """A bad scenario or input file: the message names the key (or file and line)."""
    def __init__(self, message, key=None):
        super().__init__(message)
        self.key = key
)",
           m.attr("__dict__"));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object error = py::module_::import("granpile._granpile")
                                   .attr("InputError")(e.what(), keyNamedIn(e.what()));
      PyErr_SetObject(error.get_type().ptr(), error.ptr());
    } catch (const OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<ScenarioSpec>(m, "Scenario", "a checked scenario")
      .def_static(
          "from_file",
          [](const std::string& path, const std::vector<std::string>& overrides) {
            return parseScenarioFile(path, overrides);
          },
          py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
          "parse a scenario file, with 'key=value' overrides as --set gives them")
      .def_static(
          "from_dict",
          [](const py::dict& d) { return parseScenarioText(scenarioText(d), "<dict>"); },
          py::arg("d"), "a scenario from a dict of tables: {'pile': {'L': 40}, ...}")
      .def_property_readonly("text", [](const ScenarioSpec& s) { return s.text; })
      .def_property_readonly("name", [](const ScenarioSpec& s) { return s.name; });

  py::class_<RunOutcome, std::shared_ptr<RunOutcome>>(m, "Result", "a run's final state")
      .def_property_readonly(
          "particles",
          [](const py::object& self) { return particlesOf(self.cast<Outcome>(), self); })
      .def_property_readonly(
          "contacts", [](const py::object& self) { return contactsOf(self.cast<Outcome>(), self); })
      .def_property_readonly(
          "rows", [](const py::object& self) { return rowsOf(self.cast<Outcome>(), self); })
      .def_property_readonly(
          "summary",
          [](const RunOutcome& o) {
            return py::module_::import("json").attr("loads")(summaryJson(o).dump());
          })
      .def(
          "save",
          [](const RunOutcome& o, const std::string& dir) {
            std::filesystem::create_directories(dir);
            writeRunOutputs(dir, o);
          },
          py::arg("dir"), "write the run's files into dir, as granpile run does");

  m.def("run", &runScenario, py::arg("scenario"), py::arg("progress") = py::none(),
        "relax the scenario's pile; progress(check) is called at each check");
  m.def("ensemble", &ensembleOf, py::arg("scenario"), py::arg("realisations"), py::arg("seed") = 1,
        "the grain-by-grain statistics of realisations seed, seed + 1, ...");
  m.def(
      "fields",
      [](const Outcome& o, double width, double grid, const std::string& kernel) {
        return fieldsOf(o, width, grid, kernel);
      },
      py::arg("result"), py::arg("width") = 2.0, py::arg("grid") = 0.5, py::arg("kernel") = "lucy",
      "coarse-grained fields (widths in d0)");
}
