#include "analysis/run_series.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/h5io.hpp"
#include "common/errors.hpp"

namespace chutewave::analysis {

namespace {

// Sample spacing may jitter by rounding of step times; 1 % of the spacing is far below what
// would shift a spectral peak, and far above the rounding of t = step * dt.
constexpr double sampling_tolerance = 0.01;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

void check_finite(const std::vector<double>& v, const std::vector<double>& t, std::size_t stride,
                  const std::string& path, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      const std::size_t row = i / stride;
      std::string msg = path + ": " + name + " holds " + (std::isnan(v[i]) ? "NaN" : "infinity") +
                        " at row " + std::to_string(row);
      if (row < t.size() && std::isfinite(t[row])) msg += " (t = " + fmt(t[row]) + " s)";
      throw InputError(msg);
    }
  }
}

std::vector<double> column(const std::vector<double>& rows3, std::size_t c) {
  std::vector<double> out(rows3.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = rows3[3 * i + c];
  return out;
}

std::optional<double> phi_from_config(const std::string& yaml_text) {
  // The resolved config is informative here: if it cannot be read, phi_target is just unknown.
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (root && root.IsMap() && root["particles"] && root["particles"].IsMap()) {
      const YAML::Node p = root["particles"];
      if (p["phi"] && p["phi"].IsScalar()) return p["phi"].as<double>();
      // A state from a file thinned to a target (particles.initial.phi, issue 21).
      if (p["initial"] && p["initial"].IsMap() && p["initial"]["phi"] &&
          p["initial"]["phi"].IsScalar())
        return p["initial"]["phi"].as<double>();
    }
  } catch (const YAML::Exception&) {
  }
  return std::nullopt;
}

}  // namespace

std::string wall_code(const std::string& kind) {
  if (kind == "flat-rough") return "FR";
  if (kind == "bumpy-smooth") return "BS";
  return kind;
}

RunSeries read_run_series(const std::string& path) {
  h5::Handle file = h5::open_read(path);
  const hid_t f = file.get();
  if (!h5::has_attribute(f, "format"))
    throw InputError(path + ": no 'format' attribute; not a run file (expected format = \"" +
                     std::string(run_format) + "\")");
  const std::string format = h5::read_string_attribute(f, "format", path);
  if (format != run_format)
    throw InputError(path + ": format is \"" + format + "\", expected \"" + run_format + "\"");

  RunSeries r;
  r.path = path;
  r.d = h5::read_double_attribute(f, "d", path);
  r.g = h5::read_double_attribute(f, "g", path);
  if (!(std::isfinite(r.d) && r.d > 0.0))
    throw InputError(path + ": attribute d = " + fmt(r.d) + " must be a positive diameter (m)");
  if (!(std::isfinite(r.g) && r.g > 0.0))
    throw InputError(path + ": attribute g = " + fmt(r.g) + " must be a positive gravity (m/s^2)");
  r.seed = h5::read_int_attribute(f, "seed", path);
  r.phi_actual = h5::read_double_attribute(f, "phi_actual", path);
  r.wall_lo = h5::read_string_attribute(f, "wall_lo", path);
  r.wall_hi = h5::read_string_attribute(f, "wall_hi", path);
  // Absent in files written before walls had parameters (issue 17).
  if (h5::has_attribute(f, "wall_lo_params"))
    r.wall_lo_params = h5::read_string_attribute(f, "wall_lo_params", path);
  if (h5::has_attribute(f, "wall_hi_params"))
    r.wall_hi_params = h5::read_string_attribute(f, "wall_hi_params", path);
  // Only in runs whose initial state came from a file (issue 21).
  if (h5::has_attribute(f, "initial_state"))
    r.initial_state = h5::read_string_attribute(f, "initial_state", path);
  // Only in runs with time.settle: the rule, the outcome and every check (docs/output.md).
  if (h5::has_attribute(f, "settle")) {
    r.settle = h5::read_string_attribute(f, "settle", path);
    const nlohmann::json j = nlohmann::json::parse(r.settle, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("rule") || !j["rule"].is_object() ||
        !j.contains("settled") || !j["settled"].is_boolean())
      throw InputError(path +
                       ": attribute settle is not a JSON object with a rule and settled (true "
                       "or false)");
    r.settled = j["settled"].get<bool>();
  }
  if (h5::has_attribute(f, "config_yaml")) {
    r.config_yaml = h5::read_string_attribute(f, "config_yaml", path);
    r.phi_target = phi_from_config(r.config_yaml);
  }

  std::vector<hsize_t> dims;
  r.t = h5::read_doubles(f, "series/t", path, dims);
  if (dims.size() != 1) throw InputError(path + ": /series/t must be one-dimensional");
  const std::size_t s = r.t.size();
  check_finite(r.t, r.t, 1, path, "/series/t");

  const auto rows3 = [&](const std::string& name) {
    std::vector<double> v = h5::read_doubles(f, "series/" + name, path, dims);
    if (dims.size() != 2 || dims[0] != s || dims[1] != 3)
      throw InputError(path + ": /series/" + name + " must have shape [" + std::to_string(s) +
                       ", 3] like /series/t");
    check_finite(v, r.t, 3, path, "/series/" + name);
    return v;
  };
  const auto rows1 = [&](const std::string& name) {
    std::vector<double> v = h5::read_doubles(f, "series/" + name, path, dims);
    if (dims.size() != 1 || dims[0] != s)
      throw InputError(path + ": /series/" + name + " must have " + std::to_string(s) +
                       " rows like /series/t");
    check_finite(v, r.t, 1, path, "/series/" + name);
    return v;
  };
  r.com_z = column(rows3("com"), 2);
  r.vel_y = column(rows3("vel"), 1);
  r.temperature_lo = rows1("temperature_lo");
  r.temperature_hi = rows1("temperature_hi");

  if (s < 2) throw InputError(path + ": /series has " + std::to_string(s) + " rows; need >= 2");
  const double dt = (r.t.back() - r.t.front()) / static_cast<double>(s - 1);
  for (std::size_t i = 1; i < s; ++i) {
    const double step = r.t[i] - r.t[i - 1];
    if (!(step > 0.0))
      throw InputError(path + ": /series/t is not strictly increasing at row " + std::to_string(i) +
                       " (t = " + fmt(r.t[i]) + " s)");
    if (std::abs(step - dt) > sampling_tolerance * dt)
      throw InputError(path + ": /series/t is not uniformly sampled at row " + std::to_string(i) +
                       " (step " + fmt(step) + " s, mean step " + fmt(dt) + " s)");
  }
  return r;
}

}  // namespace chutewave::analysis
