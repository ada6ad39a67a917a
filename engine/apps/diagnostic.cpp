#include "apps/diagnostic.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace chutewave {

namespace {

using nlohmann::json;

// JSON has no NaN or infinity (nlohmann writes them as null, which would read as "absent").
json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

template <class T>
json optional(const std::optional<T>& v) {
  if (!v) return nullptr;
  if constexpr (std::is_floating_point_v<T>)
    return number(*v);
  else
    return *v;
}

json vector3(const std::optional<std::array<double, 3>>& v) {
  if (!v) return nullptr;
  return json::array({number((*v)[0]), number((*v)[1]), number((*v)[2])});
}

// One line whatever the message holds: dump() escapes newlines; invalid UTF-8 (a key copied
// from a broken config) is replaced rather than thrown.
std::string line(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

std::string diagnostic_line(const InputError& e) {
  json j = {{"exit_code", exit_code::bad_input}, {"kind", "bad-input"}, {"message", e.what()}};
  j["key"] = e.key().empty() ? json(nullptr) : json(e.key());
  return line(j);
}

std::string diagnostic_line(const NumericalError& e) {
  const GuardFailure& f = e.failure();
  json j = {{"exit_code", exit_code::numerical}, {"kind", f.kind}, {"message", e.what()}};
  j["step"] = optional(f.step);
  j["time"] = optional(f.time);
  j["overlap_d"] = optional(f.overlap_d);
  j["bound_d"] = optional(f.bound_d);
  j["particle"] = optional(f.particle);
  j["partner"] = f.partner_particle       ? json(*f.partner_particle)
                 : f.partner_wall.empty() ? json(nullptr)
                                          : json(f.partner_wall);
  j["position"] = vector3(f.position);
  j["velocity"] = vector3(f.velocity);
  return line(j);
}

std::string signal_diagnostic_line(const std::string& message) {
  return line({{"exit_code", exit_code::signalled}, {"kind", "signal"}, {"message", message}});
}

}  // namespace chutewave
