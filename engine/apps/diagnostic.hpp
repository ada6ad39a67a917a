#pragma once
// chute's machine-readable diagnostic: when it exits with 2, 3 or 4, the last line of stderr is
// one JSON object (docs/engine.md, "Diagnostics"), built from the fields the exceptions carry.
#include <string>

#include "common/errors.hpp"

namespace chutewave {

// {"exit_code": 2, "kind": "bad-input", "message", "key": the config key or null}
std::string diagnostic_line(const InputError& e);

// {"exit_code": 4, "kind", "message", "step", "time", "overlap_d", "bound_d", "particle",
//  "partner", "position", "velocity"}; absent fields are null, a non-finite number is "nan", "inf" or "-inf".
std::string diagnostic_line(const NumericalError& e);

// {"exit_code": 3, "kind": "signal", "message"}
std::string signal_diagnostic_line(const std::string& message);

}  // namespace chutewave
