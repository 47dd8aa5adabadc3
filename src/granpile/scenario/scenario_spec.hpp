#pragma once
/// ScenarioSpec: what a scenario file says, as plain data with the documented defaults.
///
/// An unset std::optional means "derive it from the pile" (see docs/physics.md). The parser
/// fills this (enumerated text keys as enums, scenario_schema.hpp); planRun() turns it into a World
/// and RelaxSettings.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "granpile/analysis/cg_kernel.hpp"
#include "granpile/relax/relax_settings.hpp"
#include "granpile/shape/convex_polygon.hpp"

namespace granpile {

/// The grains' shape.
enum class PileShape { Disk, Polygon };

/// Where the grains come from.
enum class PileBuilder { Lattice, File };

/// [pile]
struct PileSection {
  PileBuilder builder = PileBuilder::Lattice;  ///< the paper's 30-degree pile, or a grains file
  std::string file;          ///< "file": the grains file, relative to the scenario file's folder
  int bottomCount = 100;     ///< L
  double diameter = 1.5e-3;  ///< d0, m
  double density = 2500.0;   ///< kg/m^3
  std::optional<double> thickness;      ///< m; default d0
  std::optional<double> bottomSpacing;  ///< m; default d0
  PileShape shape = PileShape::Disk;    ///< disks or regular polygons
  int sides = 12;                       ///< polygons: vertices of the regular polygon
  PolygonSize polygonSize = PolygonSize::Circumscribed;  ///< polygons: which diameter is d0
  double angleDegrees = 0.0;  ///< polygons: direction of one vertex from +x
  /// Grains removed from the lattice: [row M >= 1, index from the left from 0].
  std::vector<std::array<long, 2>> vacancies;
};

/// How the grains' size fluctuations xi are drawn (d_i = d0 (1 + xi)).
enum class SizeDistribution { Uniform, Gaussian, Bidisperse };
/// How a disordered grain's mass follows its size.
enum class DisorderMass { Area, Constant };
/// When the sizes are put on the pile.
enum class DisorderProtocol { Grow, Initial };

/// [disorder]
struct DisorderSection {
  double size = 0.0;  ///< r: uniform xi in [-r/2, r/2], gaussian sd, (bidisperse: unused)
  SizeDistribution distribution = SizeDistribution::Uniform;
  double fraction = 0.5;  ///< bidisperse: the share of grains of `ratio` d0
  double ratio = 1.0;     ///< bidisperse: their diameter over d0
  long seed = 1;          ///< the same seed, the same pile
  DisorderMass mass = DisorderMass::Area;
  DisorderProtocol protocol = DisorderProtocol::Grow;
  int steps = 10;       ///< "grow": equal increments from d0 to d_i, relaxed after each
  bool bottom = false;  ///< whether the fixed bottom row is disordered too
};

/// [contact]
struct ContactSection {
  double exponent = 0.0;                      ///< e = e1 = e2 of Eqs. (1), (2)
  std::optional<double> stiffness;            ///< k_e, N/m^(1+e); default from max_overlap
  double maxOverlap = 1e-4;                   ///< largest static overlap wanted, in units of d0
  std::optional<double> damping;              ///< mu_e, N s/m^(1+e)
  std::optional<double> restitution;          ///< e_n of a mobile-mobile collision (e = 0 only)
  std::optional<double> dampingRatio;         ///< fraction of critical damping; default 0.2
  std::optional<double> modulus;              ///< E of the overlap-area law, N/m (polygons)
  std::optional<double> viscosity;            ///< eta of the overlap-area law, N s/m (polygons)
  double friction = 0.0;                      ///< mu of the Coulomb limit |F_t| <= mu |F_n|
  std::optional<double> tangentialRatio;      ///< k_t / K_n; default 2/7
  std::optional<double> tangentialStiffness;  ///< disks: k_t = this delta^e, N/m^(1+e)
  double tangentialDamping = 0.0;             ///< gamma_t, N s/m
  double rollingFriction = 0.0;               ///< mu_r of the rolling torque |M| <= mu_r R* |F_n|
};

/// [gravity]
struct GravitySection {
  double g = 9.81;                 ///< m/s^2
  std::optional<double> rampTime;  ///< s; default from the pile's slowest mode
};

/// [relax]
struct RelaxSection {
  RelaxMethod method = RelaxMethod::Md;               ///< damped Gear MD, FIRE 2.0 or Newton
  std::optional<double> dt;                           ///< s; default t_c / 50
  bool checkDt = true;                                ///< refuse an unstable dt
  bool checkMinimum = true;                           ///< disk laws: is the end a minimum?
  bool coarseStart = true;                            ///< Newton: start from the static pile L/2
  Factorisation factorisation = Factorisation::Auto;  ///< Newton's sparse Cholesky kind
  bool mirrorSymmetry = true;           ///< Newton: a symmetric pile in its symmetric half
  std::optional<double> globalDamping;  ///< 1/s; default from the pile's slowest mode
  /// "md": gamma follows the slowest motion; default: on unless globalDamping is given
  std::optional<bool> adaptiveDamping;
  double keOverPe = 1e-8;         ///< E_kin/E_pot threshold
  double residual = 1e-4;         ///< max |F_i|/(m_i g) threshold
  std::optional<double> maxTime;  ///< s of simulated time after which MD and FIRE stop
  long maxSteps = 2000000;        ///< step limit
  long checkEvery = 100;          ///< steps between checks
  double skin = 0.05;             ///< Verlet skin in units of d0
  double abortOverlap = 0.1;      ///< abort when an overlap exceeds this fraction of d
  /// Abort when E_kin rises this many checks in a row; default: one period of the pile's slowest
  /// mode, and at least 50.
  std::optional<long> abortKeRisingChecks;
  /// Abort when the residual has not halved for this many checks after the ramp; default: 20
  /// periods of the pile's slowest mode, and at least 500.
  std::optional<long> abortStagnantChecks;
};

/// Each grain's volume in the stress: the lattice cell, or its radical Voronoi cell.
enum class StressVolume { Lattice, Voronoi };

/// [analysis]
struct AnalysisSection {
  StressVolume volume = StressVolume::Lattice;
};

/// [fields]: the coarse-grained fields at the end of the run (analysis/coarse_grain.hpp).
struct FieldsSection {
  std::optional<double> width;  ///< w in d0; unset: no fields
  double grid = 0.5;            ///< grid spacing in d0
  CgKernelKind kernel = CgKernelKind::Lucy;
};

/// A whole scenario.
struct ScenarioSpec {
  std::string name = "pile";  ///< free text, echoed in summary.json
  PileSection pile;
  ContactSection contact;
  GravitySection gravity;
  RelaxSection relax;
  DisorderSection disorder;
  AnalysisSection analysis;
  FieldsSection fields;
  /// Where each key that was set came from: "file.toml:12" or "--set". Used in error messages.
  std::map<std::string, std::string> origin;
  std::string source;                  ///< the scenario file's path (or a stand-in name)
  std::string text;                    ///< the scenario file's text, for checkpoints
  std::vector<std::string> overrides;  ///< the --set overrides applied, in order
};

}  // namespace granpile
