// The current time in UTC, as the provenance attributes of every file the binaries write record
// it. One definition, so that run.h5, spectrum files and metrics.json agree on the format.
#pragma once

#include <ctime>
#include <string>

namespace chutewave {

// Current UTC time as ISO 8601 to the second ("2026-12-15T00:12:34Z").
inline std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace chutewave
