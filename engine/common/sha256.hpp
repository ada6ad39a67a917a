#pragma once
// SHA-256 (FIPS 180-4) of files and strings, for provenance. It lives in common so that both the
// output library and the analysis (which links none of the simulation libraries) share it.
#include <string>
#include <string_view>

namespace chutewave {

std::string sha256_hex(std::string_view data);
// Hash of a file's bytes; throws InputError naming the file if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace chutewave
