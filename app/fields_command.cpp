#include "fields_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <map>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/core/parallel.hpp"
#include "granpile/io/atomic_file.hpp"
#include "granpile/io/csv_tables.hpp"
#include "granpile/io/vtk_files.hpp"
#include "granpile/scenario/run_folder.hpp"
#include "python_runner.hpp"

namespace granpile {
namespace fs = std::filesystem;

namespace {
CgKernelKind kernelKind(const std::string& name) {
  const std::map<std::string, CgKernelKind> kinds = {{"gauss", CgKernelKind::Gauss},
                                                     {"lucy", CgKernelKind::Lucy},
                                                     {"heaviside", CgKernelKind::Heaviside}};
  const auto it = kinds.find(name);
  if (it == kinds.end()) {
    throw InputError(fmt::format("--kernel {}: must be gauss, lucy or heaviside", name));
  }
  return it->second;
}
}  // namespace

int fieldsCommand(const FieldsOptions& o) {
  const CgKernelKind kind = kernelKind(o.kernel);
  if (!(o.width > 0.0) || !(o.grid > 0.0)) {
    throw InputError(
        fmt::format("--width {} and --grid {} must be positive (units of d0)", o.width, o.grid));
  }
  const fs::path dir = o.runDir, out = o.out.empty() ? o.runDir : o.out;
  const RunFolderState s = readRunFolder(dir);
  const double d0 = s.diameter;
  const CgKernel kernel(kind, o.width * d0);
  const CgGrid grid = CgGrid::covering(s.particles, o.grid * d0, kernel.cutoff());
  if (grid.size() > 100'000'000) {
    throw InputError(fmt::format("--grid {} d0 makes {} x {} points: give a coarser grid", o.grid,
                                 grid.nx, grid.nz));
  }
  const auto start = std::chrono::steady_clock::now();
  const CgFields f = coarseGrain(s.particles, s.contacts, kernel, grid, s.gravity);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print(stderr,
             "granpile: fields of {} grains, {} contacts on {} x {} points ({} kernel, "
             "w = {} d0) in {:.2f} s\n",
             s.particles.size(), s.contacts.size(), grid.nx, grid.nz, o.kernel, o.width, seconds);
  fs::create_directories(out);
  const double scale = s.width / s.mobileWeight;  // S = sigma l / (m g), as rows.csv's
  // Formatting the numbers is most of the time: the two files on two threads. An exception may
  // not leave an OpenMP thread, so each task keeps its own.
  std::exception_ptr failures[2];
  parallelTasks(2, [&](int k) {
    try {
      writeFileAtomically(out / (k == 0 ? "fields.csv" : "fields.vti"), [&](std::ostream& s) {
        TextStream text(s);
        if (k == 0) {
          writeFieldsCsv(text, f, scale);
        } else {
          writeFieldsVti(text, f, scale);
        }
      });
    } catch (...) {
      failures[k] = std::current_exception();
    }
  });
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  fmt::print(stderr, "granpile: wrote {} and {}\n", (out / "fields.csv").string(),
             (out / "fields.vti").string());
  return runPythonScript("plot_fields.py", {dir.string(), "--out", out.string()});
}

}  // namespace granpile
