#pragma once
// chute-analyze's command line (docs/design.md §4), as a function so tests can call it directly:
//   chute-analyze spectrum RUN.h5 --out SPECTRUM.h5 [--config STUDY.yaml]
//   chute-analyze classify RUN.h5 SPECTRUM.h5 --out METRICS.json [--config STUDY.yaml]
//   chute-analyze estimate SERIES [--key K] [--time K | --dt S] [--first I] [--count N] [--block S]
//                 [--min-blocks N] [--min-neff N] [--grid N] [--out EST.json]   (JSON on stdout)
//   chute-analyze --version
// Returns the exit code: 0 done, 2 bad input (message on err naming the file or key), 1 any
// other failure (e.g. an output that cannot be written).
#include <ostream>
#include <string>
#include <vector>

namespace chutewave::analysis {

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace chutewave::analysis
