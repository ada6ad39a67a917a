// chute: the simulation executable (docs/design.md §3). Thin: argument parsing and exit codes only.
//   chute run CONFIG.yaml --out RUN.h5 [--threads N] [--resume]
//   chute validate CONFIG.yaml
//   chute walls --json [WALL] [--config CONFIG.yaml]
//   chute settle RUN.h5 --config CONFIG.yaml   (CONFIG's settle rule replayed over RUN's /series)
//   chute --version
// Exit codes: 0 done, 2 bad input, 3 stopped by a signal (checkpoint written), 4 numerical
// failure, 1 anything else (e.g. a file system error while writing). After 2, 3 and 4 the last
// line of stderr is a JSON diagnostic (apps/diagnostic.hpp) below the English one.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/diagnostic.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "config/load.hpp"
#include "integrator/simulation.hpp"
#include "output/output.hpp"
#include "settle/settle.hpp"
#include "setup/packing.hpp"

namespace cw = chutewave;

namespace {

const char* usage =
    "usage: chute run CONFIG.yaml --out RUN.h5 [--threads N] [--resume]\n"
    "       chute validate CONFIG.yaml\n"
    "       chute walls --json [WALL] [--config CONFIG.yaml]\n"
    "       chute settle RUN.h5 --config CONFIG.yaml\n"
    "       chute --version\n";

int parse_threads(const std::string& s) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || n < 1 || n > 4096)
    throw cw::InputError("--threads = " + s + ": valid: a whole number from 1 to 4096");
  return n;
}

int cmd_run(const std::vector<std::string>& args) {
  std::string config, out;
  int threads = 1;
  bool resume = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--out" || a == "--threads") {
      if (k + 1 >= args.size()) throw cw::InputError(a + " needs a value\n" + usage);
      if (a == "--out")
        out = args[++k];
      else
        threads = parse_threads(args[++k]);
    } else if (a == "--resume") {
      resume = true;
    } else if (!a.empty() && a[0] == '-') {
      throw cw::InputError("unknown option " + a + "\n" + usage);
    } else if (config.empty()) {
      config = a;
    } else {
      throw cw::InputError("unexpected argument " + a + "\n" + usage);
    }
  }
  if (config.empty()) throw cw::InputError(std::string("run: CONFIG.yaml missing\n") + usage);
  if (out.empty()) throw cw::InputError(std::string("run: --out RUN.h5 missing\n") + usage);
  const cw::Config cfg = cw::load_config(config);
  // Fail before the run, not after it, when the result could not be written.
  const std::filesystem::path dir = std::filesystem::absolute(out).parent_path();
  if (!std::filesystem::is_directory(dir) || access(dir.c_str(), W_OK) != 0)
    throw cw::InputError("--out " + out + ": directory " + dir.string() +
                         " does not exist or is not writable");
  omp_set_dynamic(0);
  omp_set_num_threads(threads);
  cw::install_signal_handlers();
  cw::RunOptions opt;
  opt.out_path = out;
  opt.threads = threads;
  opt.resume = resume;
  opt.progress = &std::cerr;
  opt.progress_tty = isatty(STDERR_FILENO) != 0;
  if (cw::run_simulation(cfg, opt) == cw::RunStatus::done) return cw::exit_code::ok;
  std::cerr << cw::signal_diagnostic_line("stopped by a signal; checkpoint written to " + out +
                                          ".checkpoint.h5 (continue with --resume)")
            << '\n';
  return cw::exit_code::signalled;
}

int cmd_validate(const std::vector<std::string>& args) {
  if (args.size() != 1)
    throw cw::InputError(std::string("validate takes one CONFIG.yaml\n") + usage);
  const cw::Config cfg = cw::load_config(args[0]);
  const cw::Derived der = cw::derive(cfg);
  const cw::Packing pk = cw::initial_state(cfg);
  double dmax = 0.0;
  for (double r : pk.particles.radius) dmax = std::max(dmax, 2.0 * r);
  cw::Simulation::check_geometry(cfg, dmax);
  std::cout << cw::describe(cfg, der, pk.particles.size(), pk.phi_actual);
  if (pk.origin) std::cout << cw::describe_initial(*pk.origin);
  std::cout << cw::describe_walls(cfg);
  return cw::exit_code::ok;
}

// The settle rule of CONFIG.yaml (time.t_end, time.settle, analysis) replayed over RUN.h5's
// /series: every check, and where a run under that rule would have stopped (settle/settle.hpp),
// as the JSON of run.h5's settle attribute plus `stopped` (false when the record ends first).
int cmd_settle(const std::vector<std::string>& args) {
  std::string run, config;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--config") {
      if (k + 1 >= args.size())
        throw cw::InputError("--config needs a value\n" + std::string(usage));
      config = args[++k];
    } else if (run.empty() && !(args[k].size() > 1 && args[k][0] == '-')) {
      run = args[k];
    } else {
      throw cw::InputError("settle: unexpected argument " + args[k] + "\n" + usage);
    }
  }
  if (run.empty() || config.empty())
    throw cw::InputError(std::string("settle: RUN.h5 and --config CONFIG.yaml are required\n") +
                         usage);
  const cw::Config cfg = cw::load_config(config);
  if (!cfg.time.settle)
    throw cw::InputError(config + ": time.settle: missing; valid: a config with a settle rule",
                         "time.settle");
  cw::RunInfo info;
  cw::RunRecord rec;
  cw::read_run_file(run, info, rec);
  const cw::SettleMonitor m = cw::replay_settle(cfg, rec.series);
  if (m.checks().empty())
    throw cw::InputError(run + ": /series ends before the first check of " + config +
                         "'s settle rule");
  const double t_end = m.stopped() ? m.checks().back().t_s : rec.series.back().t;
  auto j = nlohmann::json::parse(m.json(t_end));
  j["stopped"] = m.stopped();
  j["run"] = run;
  std::cout << j.dump(1) << '\n';
  return cw::exit_code::ok;
}

// The wall grammar (config/wall_grammar.hpp) as JSON; given a wall (a name or a YAML/JSON
// mapping), its parameters resolved against CONFIG.yaml's (or the defaults), label and class.
int cmd_walls(const std::vector<std::string>& args) {
  bool json = false;
  std::string wall, config;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--json") {
      json = true;
    } else if (args[k] == "--config") {
      if (k + 1 >= args.size())
        throw cw::InputError("--config needs a value\n" + std::string(usage));
      config = args[++k];
    } else if (wall.empty() && !(args[k].size() > 1 && args[k][0] == '-')) {
      wall = args[k];
    } else {
      throw cw::InputError("walls: unexpected argument " + args[k] + "\n" + usage);
    }
  }
  if (!json) throw cw::InputError(std::string("walls: --json missing (the only format)\n") + usage);
  if (wall.empty()) {
    std::cout << cw::wall_grammar_json();
    return cw::exit_code::ok;
  }
  cw::Config cfg = config.empty() ? cw::Config{} : cw::load_config(config);
  cfg.walls.lo = cw::parse_wall(wall, "wall", "wall");
  cw::validate_wall(cfg, 0, "wall");
  std::cout << cw::wall_json(cfg, 0);
  return cw::exit_code::ok;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw cw::InputError(std::string("no command\n") + usage);
    if (args[0] == "--version") {
      std::cout << "chute " << cw::build::version << " (git " << cw::build::git_commit
                << (cw::build::git_dirty ? "-dirty" : "") << ", " << cw::build::compiler << ")\n";
      return cw::exit_code::ok;
    }
    if (args[0] == "--help" || args[0] == "-h") {
      std::cout << usage;
      return cw::exit_code::ok;
    }
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "run") return cmd_run(rest);
    if (args[0] == "validate") return cmd_validate(rest);
    if (args[0] == "walls") return cmd_walls(rest);
    if (args[0] == "settle") return cmd_settle(rest);
    throw cw::InputError("unknown command " + args[0] + "\n" + usage);
  } catch (const cw::InputError& e) {
    std::cerr << "chute: error: " << e.what() << '\n' << cw::diagnostic_line(e) << '\n';
    return cw::exit_code::bad_input;
  } catch (const cw::NumericalError& e) {
    std::cerr << "chute: numerical failure: " << e.what() << '\n' << cw::diagnostic_line(e) << '\n';
    return cw::exit_code::numerical;
  } catch (const std::exception& e) {
    std::cerr << "chute: failure: " << e.what() << '\n';
    return 1;
  }
}
