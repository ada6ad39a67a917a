// chute-config-fuzz: loads each config named on the command line (or one path a line in
// --list FILE) exactly as `chute validate` does before packing: load_config -> validate ->
// derive -> schedule. Prints one line per file,
// "<path>\t<ok|input_error|other>\t<message>\t<the InputError's config key, or nothing>", flushed,
// so a crash or hang is pinned to the file after the last line printed. Test-only: the fuzz test of
// tests/robustness drives it with 1000+ mutated configs.
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "config/schedule.hpp"

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';  // keeps one result per line
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--list" && i + 1 < argc) {
      std::ifstream in(argv[++i]);
      for (std::string line; std::getline(in, line);)
        if (!line.empty()) paths.push_back(line);
    } else {
      paths.push_back(a);
    }
  }
  for (const std::string& path : paths) {
    std::string status = "ok", message, key;
    try {
      const chutewave::Config config = chutewave::load_config(path);
      chutewave::derive(config);
      chutewave::schedule(config);
    } catch (const chutewave::InputError& e) {
      status = "input_error";
      message = e.what();
      key = e.key();
    } catch (const std::exception& e) {
      status = "other";
      message = e.what();
    } catch (...) {
      status = "other";
      message = "unknown exception";
    }
    std::cout << path << '\t' << status << '\t' << one_line(message) << '\t' << one_line(key)
              << std::endl;
  }
  return 0;
}
