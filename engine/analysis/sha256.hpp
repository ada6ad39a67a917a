#pragma once
// SHA-256 (FIPS 180-4) of files and strings, for the provenance of analysis outputs. The output
// library has one too, but the analysis links none of the simulation libraries (design §4).
#include <string>
#include <string_view>

namespace chutewave::analysis {

std::string sha256_hex(std::string_view data);
// Hash of a file's bytes; throws InputError naming the file if it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace chutewave::analysis
