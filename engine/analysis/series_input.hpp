#pragma once
// One series read for `chute-analyze estimate` (docs/analysis.md, "Estimates with errors"): a
// dataset (or one column of it) of an HDF5 file, or one column of a text file, with its sample
// spacing.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace chutewave::analysis {

struct SeriesRequest {
  // HDF5: the dataset, e.g. /series/vel; a 2-D dataset needs `component` (its column). Text: the
  // column, a 0-based index or a name from the header line ("" = column 0).
  std::string key;
  std::optional<std::size_t> component;
  // The times, a dataset or column like `key` (for HDF5, /series/t is used when it exists and
  // has as many rows); they must be uniform to 1 % of the spacing. Or the spacing itself.
  std::string time_key;
  std::optional<double> dt;
};

struct SeriesInput {
  std::string source;  // the file and what was read from it, for messages and the output
  std::vector<double> x;
  double dt = 0.0;
  double t0 = 0.0;  // time of the first sample (0 without times)
};

// Reads the series: an HDF5 file (by its signature) or else text, whitespace- or comma-separated
// columns with '#' comments and an optional header line of names. Throws InputError naming the
// file and the key, column or line at fault: a missing file, dataset or column, a non-number,
// NaN or infinity, rows of unequal length, non-uniform or decreasing times, fewer than 2
// samples, or neither times nor a positive dt.
SeriesInput read_series_input(const std::string& path, const SeriesRequest& r);

}  // namespace chutewave::analysis
