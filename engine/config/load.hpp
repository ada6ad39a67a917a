#pragma once
// Parse (yaml-cpp) -> Config structs -> validate() -> derive(). Every failure is an
// InputError whose message names the file, the dotted key and what would be valid.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace chutewave {

// Parses a run config (docs/design.md §2) and validates it. `origin` (usually the file name) starts
// every message. Unknown keys, duplicate keys, wrong types, malformed YAML, more than one YAML
// document and out-of-range values are InputErrors; arbitrary bytes never crash or hang.
// A relative particles.initial.file stays as written (relative to the working directory).
Config parse_config(const std::string& yaml_text, const std::string& origin);

// Reads and parses `path`; a relative particles.initial.file is resolved against the
// directory of `path`, so a config and its particles file travel together.
Config load_config(const std::string& path);

// Throws InputError "key = value ...; valid: range" at the first value out of range,
// including time.dt above t_c(1 m/s)/10 (docs/design.md §2).
void validate(const Config& config);

// One wall given alone (`chute walls`): a name or a YAML/JSON mapping, parsed as walls.lo/hi
// would be, messages naming `key` (e.g. "wall.friction"); checked by validate_wall().
WallSpec parse_wall(const std::string& yaml_text, const std::string& origin,
                    const std::string& key);
// The checks of one wall of `config` that validate() makes (side 0 = lo), naming `key`.
void validate_wall(const Config& config, int side, const std::string& key);

// Constants of the contact law for two nominal spheres (diameter d, density rho), computed
// once from the config: the head-on contact ODE is integrated numerically.
struct Derived {
  double particle_mass = 0.0;           // rho pi d^3 / 6, kg
  double t_contact_1ms = 0.0;           // contact duration at impact speed 1 m/s, s
  double t_contact_10ms = 0.0;          // ... at 10 m/s, s
  double restitution = 0.0;             // normal coefficient of restitution (speed-independent)
  double steps_per_contact_1ms = 0.0;   // t_contact_1ms / dt
  double steps_per_contact_10ms = 0.0;  // t_contact_10ms / dt
};
Derived derive(const Config& config);

// Room a wall takes beyond its plane: 0 for a flat wall, d_w/2 for a bumpy wall
// (its spheres' centres lie in the plane). A centre at least r + wall_clearance from the plane
// touches no wall sphere wherever the lattice sits (used for the minimum box.lz and for the
// first placement of a packing, which then lets particles into the hollows).
double wall_clearance(const WallParams& wall);

// Every key with its value, defaults filled, in the order of docs/design.md §2; doubles written in
// the shortest form that reads back to the same bits (always with '.' and a signed exponent,
// so YAML 1.1 readers such as PyYAML also see floats). parse_config(resolved_yaml(c)) == c.
std::string resolved_yaml(const Config& config);

// The text `chute validate` prints: N, phi reached, particle mass, t_c at 1 and 10 m/s,
// restitution, steps per contact, and the run's schedule.
std::string describe(const Config& config, const Derived& derived, std::size_t n,
                     double phi_actual);

// Exact comparison of every configured value (source_yaml excluded).
bool same_settings(const Config& a, const Config& b);

}  // namespace chutewave
