#include "analysis/spectrum_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "analysis/h5io.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/utc_time.hpp"

namespace chutewave::analysis {

namespace {

std::string temp_name(const std::string& path) {
  return path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
}

void commit_temp(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

}  // namespace

SpectrumRecord spectrum_of_run(const RunSeries& run, const AnalysisConfig& c) {
  SpectrumRecord r;
  r.window = analysis_window(run.t, run.vel_y, c, run.path);
  // read_run_series checked the sampling is uniform, so the mean step is the step.
  const double dt = (run.t.back() - run.t.front()) / static_cast<double>(run.t.size() - 1);
  r.spectrum = compute_spectrum(run.com_z.data() + r.window.first, r.window.count, dt, c.window,
                                c.pad_factor);
  r.config = c;
  r.d = run.d;
  r.g = run.g;
  r.run_path = run.path;
  return r;
}

double scaled_frequency(double f_hz, double d, double g) { return f_hz * std::sqrt(d / g); }

void write_file_atomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = temp_name(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << bytes;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  commit_temp(tmp, path);
}

void write_spectrum_file(const std::string& path, const SpectrumRecord& r) {
  const std::string tmp = temp_name(path);
  try {
    h5::Handle file = h5::create(tmp);
    const hid_t f = file.get();
    const Spectrum& s = r.spectrum;
    h5::write_string_attribute(f, "format", spectrum_format);
    h5::write_int_attribute(f, "peak_found", s.peak_found ? 1 : 0);
    h5::write_double_attribute(f, "frequency_hz", s.frequency_hz);
    h5::write_double_attribute(f, "scaled_frequency", scaled_frequency(s.frequency_hz, r.d, r.g));
    h5::write_double_attribute(f, "amplitude_m", s.amplitude);
    h5::write_double_attribute(f, "amplitude_d", s.amplitude / r.d);
    h5::write_double_attribute(f, "peak_power_m2", s.peak_power);
    h5::write_double_attribute(f, "prominence", s.prominence);
    h5::write_string_attribute(f, "window_function", to_string(r.config.window));
    h5::write_double_attribute(f, "t_start", r.window.t_start);
    h5::write_double_attribute(f, "t_end", r.window.t_end);
    h5::write_double_attribute(f, "skip_used", r.window.skip_used);
    h5::write_double_attribute(f, "skip", r.config.skip);
    h5::write_double_attribute(f, "t_eq_s", r.window.t_eq_s);
    h5::write_int_attribute(f, "n_samples", static_cast<std::int64_t>(s.n_samples));
    h5::write_int_attribute(f, "n_fft", static_cast<std::int64_t>(s.n_fft));
    h5::write_int_attribute(f, "pad_factor", r.config.pad_factor);
    h5::write_double_attribute(f, "sample_dt", s.sample_dt);
    h5::write_double_attribute(f, "frequency_resolution_hz", s.resolution_hz);
    h5::write_double_attribute(f, "bin_spacing_hz", s.bin_spacing_hz);
    h5::write_double_attribute(f, "d", r.d);
    h5::write_double_attribute(f, "g", r.g);
    h5::write_string_attribute(f, "source_run", r.run_path);
    h5::write_string_attribute(f, "source_run_sha256", r.run_sha256);
    h5::write_string_attribute(f, "engine_version", build::version);
    h5::write_string_attribute(f, "git_commit", build::git_commit);
    h5::write_int_attribute(f, "git_dirty", build::git_dirty ? 1 : 0);
    h5::write_string_attribute(f, "created", utc_now_iso8601());
    // The stored spectrum is for plots: every stride-th padded bin (spacing about half the native
    // resolution) up to max(sqrt(g/d), 4 f_peak). Collective waves lie far below the particle
    // frequency sqrt(g/d); a 400 s run would otherwise store millions of padded bins.
    const std::size_t stride =
        std::max<std::size_t>(1, s.n_fft / (2 * std::max<std::size_t>(1, s.n_samples)));
    const double f_max = std::max(std::sqrt(r.g / r.d), 4.0 * s.frequency_hz);
    std::vector<double> freq, power;
    for (std::size_t k = 0; k < s.frequency.size() && s.frequency[k] <= f_max; k += stride) {
      freq.push_back(s.frequency[k]);
      power.push_back(s.power[k]);
    }
    h5::write_int_attribute(f, "stored_stride", static_cast<std::int64_t>(stride));
    h5::write_double_attribute(f, "stored_max_frequency_hz", freq.empty() ? 0.0 : freq.back());
    h5::write_doubles(f, "frequency", freq, {freq.size()});
    h5::write_doubles(f, "power", power, {power.size()});
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  commit_temp(tmp, path);
}

SpectrumRecord read_spectrum_file(const std::string& path) {
  h5::Handle file = h5::open_read(path);
  const hid_t f = file.get();
  if (!h5::has_attribute(f, "format"))
    throw InputError(path + ": no 'format' attribute; not a spectrum file (expected format = \"" +
                     std::string(spectrum_format) + "\")");
  const std::string format = h5::read_string_attribute(f, "format", path);
  if (format != spectrum_format)
    throw InputError(path + ": format is \"" + format + "\", expected \"" + spectrum_format + "\"");
  SpectrumRecord r;
  Spectrum& s = r.spectrum;
  s.peak_found = h5::read_int_attribute(f, "peak_found", path) != 0;
  s.frequency_hz = h5::read_double_attribute(f, "frequency_hz", path);
  s.amplitude = h5::read_double_attribute(f, "amplitude_m", path);
  s.peak_power = h5::read_double_attribute(f, "peak_power_m2", path);
  s.prominence = h5::read_double_attribute(f, "prominence", path);
  s.n_samples = static_cast<std::size_t>(h5::read_int_attribute(f, "n_samples", path));
  s.n_fft = static_cast<std::size_t>(h5::read_int_attribute(f, "n_fft", path));
  s.sample_dt = h5::read_double_attribute(f, "sample_dt", path);
  s.resolution_hz = h5::read_double_attribute(f, "frequency_resolution_hz", path);
  s.bin_spacing_hz = h5::read_double_attribute(f, "bin_spacing_hz", path);
  r.window.t_start = h5::read_double_attribute(f, "t_start", path);
  r.window.t_end = h5::read_double_attribute(f, "t_end", path);
  r.window.skip_used = h5::read_double_attribute(f, "skip_used", path);
  r.window.t_eq_s = r.window.skip_used;
  r.window.count = s.n_samples;
  r.d = h5::read_double_attribute(f, "d", path);
  r.g = h5::read_double_attribute(f, "g", path);
  r.run_path = h5::read_string_attribute(f, "source_run", path);
  r.run_sha256 = h5::read_string_attribute(f, "source_run_sha256", path);
  for (const double v : {s.frequency_hz, s.amplitude, s.prominence, r.window.t_start})
    if (!std::isfinite(v)) throw InputError(path + ": the peak attributes hold NaN or infinity");
  std::vector<hsize_t> dims;
  s.frequency = h5::read_doubles(f, "frequency", path, dims);
  s.power = h5::read_doubles(f, "power", path, dims);
  if (s.power.size() != s.frequency.size())
    throw InputError(path + ": /power and /frequency differ in length");
  for (std::size_t k = 0; k < s.power.size(); ++k)
    if (!std::isfinite(s.power[k]) || !std::isfinite(s.frequency[k]))
      throw InputError(path + ": /power or /frequency holds NaN or infinity at row " +
                       std::to_string(k));
  return r;
}

}  // namespace chutewave::analysis
