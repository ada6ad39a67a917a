// chute-analyze: frequency extraction and regime classification of a run (docs/design.md §4).
#include <iostream>
#include <string>
#include <vector>

#include "analysis/cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return chutewave::analysis::run_cli(args, std::cout, std::cerr);
}
