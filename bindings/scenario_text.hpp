#pragma once
// A scenario given as a Python dict, {"name": "...", "pile": {"L": 40}, ...}, written as the TOML
// text the parser reads: the same keys, checks and error messages as a scenario file.

#include <pybind11/pybind11.h>

#include <string>

namespace granpile {

namespace detail {
// A TOML value: booleans, integers, floats (Python's repr, which round-trips), strings (JSON's
// escapes, valid in a TOML basic string) and lists of them.
inline std::string tomlValue(const pybind11::handle& v, const std::string& key) {
  namespace py = pybind11;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    return py::repr(v).cast<std::string>();
  }
  if (py::isinstance<py::str>(v)) {
    return py::module_::import("json").attr("dumps")(v).cast<std::string>();
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const py::handle item : v) out += (out.size() > 1 ? ", " : "") + tomlValue(item, key);
    return out + "]";
  }
  throw py::type_error("scenario key " + key + ": " + py::repr(v).cast<std::string>() +
                       " is not a boolean, number, string or list");
}
}  // namespace detail

inline std::string scenarioText(const pybind11::dict& d) {
  namespace py = pybind11;
  std::string scalars, tables;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v)) {
      tables += "[" + key + "]\n";
      for (const auto& [k2, v2] : v.cast<py::dict>()) {
        const std::string inner = py::str(k2).cast<std::string>();
        tables += inner + " = " + detail::tomlValue(v2, key + "." + inner) + "\n";
      }
    } else {
      scalars += key + " = " + detail::tomlValue(v, key) + "\n";
    }
  }
  return scalars + tables;
}

}  // namespace granpile
