#include "analysis/cli.hpp"

#include <charconv>
#include <cmath>
#include <optional>

#include "analysis/estimate_report.hpp"
#include "analysis/metrics.hpp"
#include "analysis/run_series.hpp"
#include "analysis/spectrum_file.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/sha256.hpp"
#include "common/utc_time.hpp"

namespace chutewave::analysis {

namespace {

constexpr const char* usage =
    "usage:\n"
    "  chute-analyze spectrum RUN.h5 --out SPECTRUM.h5 [--config STUDY.yaml]\n"
    "  chute-analyze classify RUN.h5 SPECTRUM.h5 --out METRICS.json [--config STUDY.yaml]\n"
    "  chute-analyze estimate SERIES [--key K] [--time K | --dt S] [--first I] [--count N]\n"
    "                [--block S] [--min-blocks N] [--min-neff N] [--grid N] [--out EST.json]\n"
    "  chute-analyze --version\n"
    "Thresholds come from the `analysis:` section of STUDY.yaml (defaults in docs/analysis.md).\n"
    "estimate: SERIES is an HDF5 file (--key DATASET[:COMPONENT], e.g. /series/vel:1; times from\n"
    "/series/t) or a text file of columns (--key COLUMN, an index or a header name; default 0).\n";

struct Args {
  std::vector<std::string> positional;
  std::string out;
  std::optional<std::string> config;
};

Args parse_args(const std::vector<std::string>& a, std::size_t from) {
  Args r;
  for (std::size_t i = from; i < a.size(); ++i) {
    if (a[i] == "--out" || a[i] == "--config") {
      if (i + 1 >= a.size()) throw InputError("option " + a[i] + " needs a path\n" + usage);
      const std::string& value = a[i + 1];
      if (a[i] == "--out") {
        r.out = value;
      } else {
        r.config = value;
      }
      ++i;
    } else if (a[i].rfind("--", 0) == 0) {
      throw InputError("unknown option " + a[i] + "\n" + usage);
    } else {
      r.positional.push_back(a[i]);
    }
  }
  if (r.out.empty()) throw InputError(std::string("--out is required\n") + usage);
  return r;
}

AnalysisConfig config_of(const Args& a) {
  return a.config ? load_analysis_config(*a.config) : AnalysisConfig{};
}

int spectrum_cmd(const Args& a, std::ostream& out) {
  if (a.positional.size() != 1)
    throw InputError(std::string("spectrum takes one RUN.h5\n") + usage);
  const RunSeries run = read_run_series(a.positional[0]);
  const AnalysisConfig c = config_of(a);
  SpectrumRecord r = spectrum_of_run(run, c);
  r.run_sha256 = sha256_file(run.path);
  write_spectrum_file(a.out, r);
  out << a.out << ": f = " << r.spectrum.frequency_hz
      << " Hz, f sqrt(d/g) = " << scaled_frequency(r.spectrum.frequency_hz, run.d, run.g)
      << ", amplitude = " << r.spectrum.amplitude << " m, prominence = " << r.spectrum.prominence
      << " over " << r.window.t_start << " .. " << r.window.t_end << " s\n";
  return exit_code::ok;
}

int classify_cmd(const Args& a, const std::vector<std::string>& argv, std::ostream& out) {
  if (a.positional.size() != 2)
    throw InputError(std::string("classify takes RUN.h5 and SPECTRUM.h5\n") + usage);
  const RunSeries run = read_run_series(a.positional[0]);
  const AnalysisConfig c = config_of(a);
  const SpectrumRecord spec = read_spectrum_file(a.positional[1]);
  const std::string run_sha = sha256_file(run.path);
  // The peak must come from this run and this window, or the classification mixes two analyses.
  if (spec.run_sha256 != run_sha)
    throw InputError(a.positional[1] + ": computed from a run with sha256 " + spec.run_sha256 +
                     ", but " + run.path + " has sha256 " + run_sha +
                     "; rerun `chute-analyze spectrum` on this run");
  const Classification k = classify(run, c, spec.spectrum);
  if (k.window.count != spec.window.count ||
      std::abs(k.window.t_start - spec.window.t_start) > 1e-9 * (1.0 + std::abs(k.window.t_start)))
    throw InputError(
        a.positional[1] + ": computed over t = " + std::to_string(spec.window.t_start) + " .. " +
        std::to_string(spec.window.t_end) + " s (" + std::to_string(spec.window.count) +
        " samples), but this config's window is " + std::to_string(k.window.t_start) + " .. " +
        std::to_string(k.window.t_end) + " s (" + std::to_string(k.window.count) +
        " samples); rerun `chute-analyze spectrum` with the same --config");
  nlohmann::json m = metrics_json(run, spec.spectrum, c, k);
  m["inputs"] = {
      {"run", {{"path", run.path}, {"sha256", run_sha}}},
      {"spectrum", {{"path", a.positional[1]}, {"sha256", sha256_file(a.positional[1])}}},
      {"config", a.config ? nlohmann::json{{"path", *a.config}, {"sha256", sha256_file(*a.config)}}
                          : nlohmann::json(nullptr)},
  };
  std::string command = "chute-analyze";
  for (const auto& s : argv) command += " " + s;
  m["provenance"]["command"] = command;
  m["provenance"]["created"] = utc_now_iso8601();
  write_file_atomic(a.out, m.dump(2) + "\n");
  out << a.out << ": " << k.regime << "\n";
  return exit_code::ok;
}

double number_option(const std::string& opt, const std::string& v) {
  double d = 0.0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), d);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(d))
    throw InputError("option " + opt + " needs a number, got '" + v + "'");
  return d;
}

std::size_t count_option(const std::string& opt, const std::string& v) {
  std::size_t n = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size())
    throw InputError("option " + opt + " needs a non-negative integer, got '" + v + "'");
  return n;
}

// --key DATASET:COMPONENT: the component is the part after the last ':' when it is all digits.
void split_key(const std::string& key, SeriesRequest& r) {
  const std::size_t colon = key.rfind(':');
  if (colon != std::string::npos && colon + 1 < key.size() &&
      key.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    r.key = key.substr(0, colon);
    r.component = count_option("--key", key.substr(colon + 1));
  } else {
    r.key = key;
  }
}

int estimate_cmd(const std::vector<std::string>& a, std::ostream& out) {
  SeriesRequest sr;
  EstimateRequest er;
  std::string path, out_path;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const std::string& opt = a[i];
    if (opt.rfind("--", 0) != 0) {
      if (!path.empty()) throw InputError(std::string("estimate takes one SERIES\n") + usage);
      path = opt;
      continue;
    }
    if (i + 1 >= a.size()) throw InputError("option " + opt + " needs a value\n" + usage);
    const std::string& v = a[++i];
    if (opt == "--key") {
      split_key(v, sr);
    } else if (opt == "--time") {
      sr.time_key = v;
    } else if (opt == "--dt") {
      sr.dt = number_option(opt, v);
    } else if (opt == "--first") {
      er.first = count_option(opt, v);
    } else if (opt == "--count") {
      er.count = count_option(opt, v);
    } else if (opt == "--block") {
      er.blocks.block_s = number_option(opt, v);
      if (!(er.blocks.block_s > 0.0)) throw InputError("option --block must be > 0 s");
    } else if (opt == "--min-blocks") {
      er.blocks.min_blocks = count_option(opt, v);
    } else if (opt == "--min-neff") {
      er.estimators.min_n_eff = number_option(opt, v);
    } else if (opt == "--grid") {
      er.equilibration.grid = count_option(opt, v);
      if (er.equilibration.grid < 1) throw InputError("option --grid must be >= 1");
    } else if (opt == "--out") {
      out_path = v;
    } else {
      throw InputError("unknown option " + opt + "\n" + usage);
    }
  }
  if (path.empty()) throw InputError(std::string("estimate takes one SERIES\n") + usage);
  const SeriesInput s = read_series_input(path, sr);
  nlohmann::json j = estimate_report(s, er);
  j["tool"] = std::string("chute-analyze ") + build::version;
  const std::string text = j.dump(2) + "\n";
  if (out_path.empty()) {
    out << text;
  } else {
    write_file_atomic(out_path, text);
    out << out_path << ": tau = " << j["autocorrelation"]["tau"]
        << " samples, t_eq = " << j["equilibration"]["t_eq_s"] << " s\n";
  }
  return exit_code::ok;
}

}  // namespace

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty()) throw InputError(std::string("no command given\n") + usage);
    const std::string& cmd = args[0];
    if (cmd == "--version") {
      out << "chute-analyze " << build::version << " (git " << build::git_commit
          << (build::git_dirty ? ", dirty" : "") << "; " << build::compiler << ")\n";
      return exit_code::ok;
    }
    if (cmd == "--help" || cmd == "-h") {
      out << usage;
      return exit_code::ok;
    }
    if (cmd == "spectrum") return spectrum_cmd(parse_args(args, 1), out);
    if (cmd == "classify") return classify_cmd(parse_args(args, 1), args, out);
    if (cmd == "estimate") return estimate_cmd(args, out);
    throw InputError("unknown command '" + cmd + "'; valid: spectrum, classify, estimate\n" +
                     usage);
  } catch (const InputError& e) {
    err << "chute-analyze: error: " << e.what() << "\n";
    return exit_code::bad_input;
  } catch (const std::exception& e) {
    err << "chute-analyze: failed: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace chutewave::analysis
