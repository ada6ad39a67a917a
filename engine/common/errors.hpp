#pragma once
// One error style for the whole engine: exceptions carrying a message, turned into an
// exit code in main() (docs/design.md §3: 2 bad input, 3 stopped by a signal, 4 numerical failure).
// Each also carries the fields of chute's machine-readable diagnostic (docs/engine.md), so that
// apps/diagnostic.cpp never reads them back out of the English.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace chutewave {

// Bad input: the message names the key or file and what would be valid. Exit code 2.
// key: the dotted config key at fault ("time.dt", "walls.lo.lattice"); empty where the fault
// is not one key: a file as a whole (unreadable, malformed YAML, a damaged run file), a command
// line argument, or a consequence of several keys that no single key owns.
struct InputError : std::runtime_error {
  explicit InputError(const std::string& message, std::string key = {})
      : std::runtime_error(message), key_(std::move(key)) {}
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

// What a numerical guard found, as the diagnostic's fields. Absent fields did not apply (an
// overlap inside a random wall layer names no step and no particle).
struct GuardFailure {
  std::string kind;  // overlap, not-finite, left-box, outside-walls
  std::optional<std::uint64_t> step;
  std::optional<double> time;       // s
  std::optional<double> overlap_d;  // largest overlap in units of d (kind overlap)
  std::optional<double> bound_d;    // the bound it went beyond, in units of d
  std::optional<std::uint64_t> particle;
  std::optional<std::uint64_t> partner_particle;  // overlap with another particle
  std::string partner_wall;                       // or with a wall: "lo", "hi"
  std::optional<std::array<double, 3>> position;  // m
  std::optional<std::array<double, 3>> velocity;  // m/s
};

// Numerical failure (NaN/Inf, overlap beyond bound, particle through a wall). Exit code 4.
struct NumericalError : std::runtime_error {
  NumericalError(const std::string& message, GuardFailure failure)
      : std::runtime_error(message), failure_(std::move(failure)) {}
  const GuardFailure& failure() const noexcept { return failure_; }

 private:
  GuardFailure failure_;
};

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int bad_input = 2;
inline constexpr int signalled = 3;
inline constexpr int numerical = 4;
}  // namespace exit_code

}  // namespace chutewave
