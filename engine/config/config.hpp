#pragma once
// A run's configuration (docs/design.md §2): plain structs with the documented defaults.
// Parse (yaml-cpp) -> these structs -> validate() (throws InputError naming key, value and
// valid range) -> derive() (constants computed once). Tests build the structs directly.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "config/wall_grammar.hpp"
#include "contact/contact_params.hpp"

namespace chutewave {

// How a wall was given: by one of the paper's names, or as a mapping of its parameters.
enum class WallKind { flat_rough, bumpy_smooth, custom };
enum class WallGeometry { flat, bumpy };
// Wall-sphere layers: hexagonal close packing (the paper's), square, or a disordered dense
// monolayer of polydisperse spheres (issue 22).
enum class WallLattice { hex, square, random };
// Which way a hex lattice's close-packed rows run: along x (across the flow) or y (along it).
enum class LatticeRows { x, y };
// How a lattice is made periodic in the box: the spacing stretched (fewer spheres, gaps),
// compressed (more spheres, overlapping neighbours: a smoother wall), or whichever of the two
// changes it less, in each direction on its own.
enum class LatticeFit { stretch, compress, nearest };

struct Box {
  double lx = 0.05, ly = 0.05, lz = 0.05;  // m; periodic in x and y, walls at z = 0 and z = lz
};

// One wall (walls.lo / walls.hi): a name, or {geometry, friction, diameter, spacing, lattice}.
// A named wall keeps the paper's meaning (flat-rough: the plane with the particles' mu;
// bumpy-smooth: the `bumpy:` spheres, no friction); wall_params() resolves either form.
struct WallSpec {
  WallKind kind = WallKind::flat_rough;
  // A custom wall's keys; diameter and spacing default to the `bumpy:` block's.
  WallGeometry geometry = WallGeometry::flat;
  double friction = 0.0;  // Coulomb coefficient at the wall; 0 = smooth (normal force only)
  std::optional<double> diameter, spacing;  // m, bumpy only (spacing: hex and square)
  WallLattice lattice = WallLattice::hex;   // bumpy only
  LatticeRows rows = LatticeRows::x;        // hex only
  LatticeFit fit = LatticeFit::stretch;     // hex and square only
  // random only: polydispersity (default particles.polydispersity), target area fraction and
  // seed (default the run's seed)
  std::optional<double> polydispersity;
  double target_coverage = default_target_coverage;
  std::optional<unsigned long long> seed;

  WallSpec() = default;
  WallSpec(WallKind k) : kind(k) {}  // NOLINT: implicit, so `walls.lo = WallKind::...` reads
  bool operator==(const WallSpec&) const = default;
  friend bool operator==(const WallSpec& w, WallKind k) { return w.kind == k; }
};

struct Walls {
  WallSpec lo{WallKind::flat_rough};
  WallSpec hi{WallKind::bumpy_smooth};
};

struct ParticleSpec {
  double diameter = 0.002;                  // nominal d, m
  double polydispersity = 0.10;             // diameters uniform in [d(1-p), d(1+p)]
  double density = 2500.0;                  // kg/m^3
  std::optional<double> phi;                // target solid fraction ...
  std::optional<std::string> initial_file;  // ... or given particles (CSV, or HDF5 run/checkpoint)
  double release_speed = 0.01;              // m/s, scale of random initial velocities
  // Transforms of a state from initial_file (setup/initial_state.hpp), applied in this
  // order: replicate, thin to initial_phi, perturb.
  std::array<int, 2> initial_replicate{1, 1};  // copies across periodic x and y
  std::optional<double> initial_phi;           // thin at random to this solid fraction
  double initial_perturb = 0.0;                // m/s, scale of seeded random velocities added
};

// Wall spheres: the `bumpy:` block (defaults of every bumpy wall) or one bumpy wall's own.
struct BumpySpec {
  double diameter = 0.002;  // wall sphere diameter d_w
  double spacing = 0.002;   // centre spacing a (before stretching to the periodic box)
  WallLattice lattice = WallLattice::hex;  // not a key of `bumpy:` (that block is always hex)
  // One wall's own (wall_params() fills them; the `bumpy:` block keeps these defaults).
  LatticeRows rows = LatticeRows::x;
  LatticeFit fit = LatticeFit::stretch;
  double polydispersity = 0.0;  // random: diameters uniform in [d_w(1-p), d_w(1+p)]
  double target_coverage =
      default_target_coverage;  // random: target fraction of the wall plane under the equators
  // random: the layer's random stream, the wall's seed (or the run's) mixed with its side by
  // wall_params(), so that lo and hi differ
  unsigned long long seed = 1;
};

// time.settle (docs/engine.md, "Settling"): from t_end on, every `window` seconds, the run is
// classified over its whole span after the transient by the analysis classifier (the run's
// `analysis:` thresholds), each criterion an estimate with its interval; the run stops when its
// regime is decided and, for a wave, the intervals of its amplitude and frequency are within
// `precision` of their values. A packing decided jammed stops at once, even before t_end; a run
// still open at `max` stops there, unsettled. Checks lie at t_end + k window (k any integer), so
// the stop step depends on the config alone.
struct SettleSpec {
  double window = 1.0;  // s, W: between checks (required, as is max: a rule states its length)
  double max = 10.0;    // s, T_max: t_end plus a whole number of windows
  // A wave's amplitude and frequency are precise enough when each 95 % half-width is at most
  // this fraction of its value.
  double precision = 0.1;
  bool operator==(const SettleSpec&) const = default;
};

struct TimeSpec {
  double dt = 1.0e-6;  // s
  double t_end = 1.0;  // s; with settle, the shortest run T_min (a jammed packing may stop earlier)
  std::optional<SettleSpec> settle;
  // The longest the run may go: settle.max, or t_end.
  double t_last() const { return settle ? settle->max : t_end; }
};

struct OutputSpec {
  double sample_every = 1.0e-3;  // s, /series rows
  double wall_layer = 0.004;     // m, slab next to each wall for temperature_lo/hi
  int profile_bins = 25;
  double profile_every = 0.1;                    // s
  std::vector<double> snapshots{0.0, 0.5, 1.0};  // s
  double checkpoint_every = 300.0;               // s of wall-clock time

  // Instantaneous profiles every profile_window_every inside [t0, t1] (/profiles_window): fine
  // enough in time for a wave's kymograph, which /profiles' long windows average away. None
  // when absent, and then the run file is as without these keys.
  std::optional<std::array<double, 2>> profile_window;  // s
  double profile_window_every = 1.0e-3;                 // s
};

struct Config {
  unsigned long long seed = 1;
  Box box;
  Walls walls;
  ParticleSpec particles;
  ContactParams contact;
  BumpySpec bumpy;
  std::array<double, 3> gravity{0.0, -9.81, 0.0};
  TimeSpec time;
  OutputSpec output;
  // `analysis:` thresholds the settle test classifies its windows with (skip and skip_fraction
  // unused: a window is judged whole); read only with time.settle.
  std::optional<analysis::AnalysisConfig> analysis;
  std::string source_yaml;  // the config file's text as read (for provenance)
};

const char* to_string(WallKind kind);   // "flat-rough" / "bumpy-smooth" / "custom"
const char* to_string(WallGeometry g);  // "flat" / "bumpy"
const char* to_string(WallLattice l);   // "hex" / "square" / "random"
const char* to_string(LatticeRows r);   // "x" / "y"
const char* to_string(LatticeFit f);    // "stretch" / "compress" / "nearest"

// What a wall acts with, whichever way it was given (side 0 = lo, 1 = hi).
struct WallParams {
  WallGeometry geometry = WallGeometry::flat;
  double friction = 0.0;  // 0: normal force only
  BumpySpec bumpy;        // bumpy walls only
};
WallParams wall_params(const Config& config, int side);
// "flat-rough" / "bumpy-smooth" for a named wall; otherwise its parameters in words, e.g.
// "bumpy hex d_w=0.003 a=0.003 mu=0" or "flat mu=0.3".
std::string wall_label(const Config& config, int side);
// FR, FS, BR or BS (wall_classes()).
std::string wall_class(const WallParams& params);
// `chute walls --json WALL`: the wall's name (null for a mapping), its parameters with every
// default filled (the keys its geometry and lattice take), its label and class.
std::string wall_json(const Config& config, int side);

}  // namespace chutewave
