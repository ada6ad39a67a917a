#pragma once
// What the config tests share: the message a parse gives, and a check that it names a part.
#include <gtest/gtest.h>

#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"

namespace chutewave::testing {

// The message of the InputError that parsing `yaml` throws ("" if it parses).
inline std::string error_of(const std::string& yaml, const std::string& origin = "run.yaml") {
  try {
    parse_config(yaml, origin);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace chutewave::testing

#define EXPECT_MENTIONS(msg, part)               \
  EXPECT_NE((msg).find(part), std::string::npos) \
      << "message should name '" << (part) << "': " << (msg)
