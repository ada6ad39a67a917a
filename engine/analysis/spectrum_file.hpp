#pragma once
// The spectrum file (format "chutewave-spectrum/1"): datasets /frequency (Hz) and /power (m^2)
// and the dominant peak, the window and the provenance as root attributes.
#include <string>

#include "analysis/analysis_config.hpp"
#include "analysis/run_series.hpp"
#include "analysis/spectrum.hpp"

namespace chutewave::analysis {

inline constexpr const char* spectrum_format = "chutewave-spectrum/1";

struct SpectrumRecord {
  Spectrum spectrum;
  AnalysisWindow window;
  AnalysisConfig config;  // window function, pad factor and skip used
  double d = 0.0, g = 0.0;
  std::string run_path, run_sha256;
};

// The spectrum of a run's z_COM over the analysis window the config chooses (run_sha256 left
// empty). Throws InputError if the series is shorter than the window.
SpectrumRecord spectrum_of_run(const RunSeries& run, const AnalysisConfig& c);

// f sqrt(d/g): the frequency in units of the particle fall time sqrt(d/g).
double scaled_frequency(double f_hz, double d, double g);

// Writes atomically (temporary name, then rename), so a killed job never leaves a partial file.
void write_spectrum_file(const std::string& path, const SpectrumRecord& r);

// Reads the peak, window and source of a spectrum file (arrays included); throws InputError
// naming the file for a missing file, a missing or wrong format attribute, or missing keys.
SpectrumRecord read_spectrum_file(const std::string& path);

// Writes bytes to path through a temporary file in the same directory and a rename.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace chutewave::analysis
