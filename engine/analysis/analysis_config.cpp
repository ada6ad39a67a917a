#include "analysis/analysis_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "common/errors.hpp"

namespace chutewave::analysis {

namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw InputError(origin + ": analysis." + key + ": " + what, "analysis." + key);
}

double as_number(const YAML::Node& n, const std::string& origin, const std::string& key) {
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(origin, key, "must be a finite number");
    return v;
  } catch (const YAML::BadConversion&) {
    fail(origin, key, "must be a number, got '" + YAML::Dump(n) + "'");
  }
}

int as_integer(const YAML::Node& n, const std::string& origin, const std::string& key) {
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    return n.as<int>();
  } catch (const YAML::BadConversion&) {
    fail(origin, key, "must be an integer, got '" + YAML::Dump(n) + "'");
  }
}

std::string range_msg(double v, const std::string& range) {
  std::ostringstream s;
  s << "value " << v << " is out of range; valid: " << range;
  return s.str();
}

}  // namespace

const char* to_string(WindowFunction w) {
  switch (w) {
    case WindowFunction::hann:
      return "hann";
    case WindowFunction::blackman:
      return "blackman";
    case WindowFunction::rectangular:
      return "rectangular";
  }
  return "hann";
}

void validate(const AnalysisConfig& c, const std::string& origin) {
  if (!(c.skip >= 0.0)) fail(origin, "skip", range_msg(c.skip, "skip >= 0 (s)"));
  if (c.pad_factor < 1 || c.pad_factor > 64)
    fail(origin, "pad_factor", range_msg(c.pad_factor, "integer 1..64"));
  if (!(c.min_n_eff >= 2.0))
    fail(origin, "min_n_eff", range_msg(c.min_n_eff, "min_n_eff >= 2 (independent samples)"));
  if (!(c.block > 0.0)) fail(origin, "block", range_msg(c.block, "block > 0 (s)"));
  if (c.min_blocks < 3 || c.min_blocks > 10000)
    fail(origin, "min_blocks", range_msg(c.min_blocks, "integer 3..10000"));
  if (!(c.accel_slope > 0.0))
    fail(origin, "accel_slope", range_msg(c.accel_slope, "accel_slope > 0 (fraction of g)"));
  if (!(c.jammed_speed >= 0.0))
    fail(origin, "jammed_speed",
         range_msg(c.jammed_speed, "jammed_speed >= 0 (fraction of sqrt(g d))"));
  if (!(c.min_prominence >= 1.0))
    fail(origin, "min_prominence", range_msg(c.min_prominence, "min_prominence >= 1 (ratio)"));
  if (!(c.oscillation_amplitude > 0.0))
    fail(origin, "oscillation_amplitude",
         range_msg(c.oscillation_amplitude, "oscillation_amplitude > 0 (fraction of d)"));
  if (!(c.decay_ratio > 0.0 && c.decay_ratio < 1.0))
    fail(origin, "decay_ratio", range_msg(c.decay_ratio, "0 < decay_ratio < 1"));
}

AnalysisConfig parse_analysis_config(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": malformed YAML: " + e.what());
  }
  AnalysisConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) throw InputError(origin + ": a study config must be a YAML mapping");
  const YAML::Node a = root["analysis"];
  if (!a || a.IsNull()) return c;
  if (!a.IsMap()) throw InputError(origin + ": analysis: must be a mapping of thresholds");

  using Setter = std::function<void(const YAML::Node&, const std::string&)>;
  const auto num = [&](double& field) -> Setter {
    return [&](const YAML::Node& n, const std::string& k) { field = as_number(n, origin, k); };
  };
  const auto integer = [&](int& field) -> Setter {
    return [&](const YAML::Node& n, const std::string& k) { field = as_integer(n, origin, k); };
  };
  const std::map<std::string, Setter> keys = {
      {"skip", num(c.skip)},
      {"window",
       [&](const YAML::Node& n, const std::string& k) {
         const std::string w = n.IsScalar() ? n.Scalar() : std::string();
         if (w == "hann") {
           c.window = WindowFunction::hann;
         } else if (w == "blackman") {
           c.window = WindowFunction::blackman;
         } else if (w == "rectangular") {
           c.window = WindowFunction::rectangular;
         } else {
           fail(origin, k, "'" + w + "' is not a window; valid: hann, blackman, rectangular");
         }
       }},
      {"pad_factor", integer(c.pad_factor)},
      {"min_n_eff", num(c.min_n_eff)},
      {"block", num(c.block)},
      {"min_blocks", integer(c.min_blocks)},
      {"accel_slope", num(c.accel_slope)},
      {"jammed_speed", num(c.jammed_speed)},
      {"min_prominence", num(c.min_prominence)},
      {"oscillation_amplitude", num(c.oscillation_amplitude)},
      {"decay_ratio", num(c.decay_ratio)},
  };
  for (const auto& kv : a) {
    const std::string key = kv.first.as<std::string>();
    const auto it = keys.find(key);
    if (it == keys.end()) {
      std::string valid;
      for (const auto& k : keys) valid += (valid.empty() ? "" : ", ") + k.first;
      fail(origin, key, "unknown key; valid keys: " + valid);
    }
    it->second(kv.second, key);
  }
  validate(c, origin);
  return c;
}

AnalysisConfig load_analysis_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read study config (missing or unreadable file)");
  std::stringstream s;
  s << in.rdbuf();
  return parse_analysis_config(s.str(), path);
}

}  // namespace chutewave::analysis
