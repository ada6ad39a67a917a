#pragma once
// One error style for the whole engine: exceptions carrying a message, turned into an
// exit code in main() (design §3: 2 bad input, 3 stopped by a signal, 4 numerical failure).
#include <stdexcept>
#include <string>

namespace chutewave {

// Bad input: the message names the key or file and what would be valid. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Numerical failure (NaN/Inf, overlap beyond bound, particle through a wall). Exit code 4.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int bad_input = 2;
inline constexpr int signalled = 3;
inline constexpr int numerical = 4;
}  // namespace exit_code

}  // namespace chutewave
