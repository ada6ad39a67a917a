// The text of a number in error messages: the shortest decimal that reads back to the same
// double (std::to_chars' round-trip guarantee), so a message quotes exactly the value it refused.
#pragma once

#include <charconv>
#include <string>

namespace chutewave {

inline std::string shortest_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace chutewave
