// The run loop of `chute run` (declared in simulation.hpp).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <utility>

#include "common/errors.hpp"
#include "common/utc_time.hpp"
#include "config/load.hpp"
#include "config/schedule.hpp"
#include "integrator/simulation.hpp"
#include "output/output.hpp"
#include "settle/settle.hpp"
#include "setup/packing.hpp"

namespace chutewave {

namespace {

volatile std::sig_atomic_t g_stop = 0;
std::atomic<std::uint64_t> g_stop_after{0};

extern "C" void on_signal(int) { g_stop = 1; }

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0.0) return "--:--:--";
  const auto t = static_cast<long long>(s + 0.5);
  std::ostringstream o;
  o << std::setfill('0') << std::setw(2) << t / 3600 << ':' << std::setw(2) << (t / 60) % 60 << ':'
    << std::setw(2) << t % 60;
  return o.str();
}

// Each bumpy wall's spheres as rows (x, y, z, d) in the order the engine numbers them.
std::array<std::vector<double>, 2> wall_spheres(const Simulation& sim) {
  std::array<std::vector<double>, 2> out;
  for (std::size_t s = 0; s < 2; ++s) {
    const WallSide& w = sim.walls().side[s];
    if (w.geometry != WallGeometry::bumpy) continue;
    for (int id = 0; id < w.lattice.spheres(); ++id) {
      const auto [x, y, r] = w.lattice.sphere(id);
      out[s].insert(out[s].end(), {x, y, w.z, 2.0 * r});
    }
  }
  return out;
}

// Bumpy lattice spacing the run used per wall (0 for a flat wall): the nearest-neighbour spacing
// of the stretched lattice that differs most from the configured a (in-row ax or across rows);
// for a random layer, the mean nearest-neighbour distance.
std::array<double, 2> bumpy_spacing(const Simulation& sim) {
  std::array<double, 2> a{};
  for (int s = 0; s < 2; ++s) {
    const WallSide& w = sim.walls().side[static_cast<std::size_t>(s)];
    if (w.geometry != WallGeometry::bumpy) continue;
    if (w.lattice.layer) {
      const std::vector<double> nn = nearest_neighbour_distances(*w.lattice.layer);
      double mean = 0.0;
      for (const double v : nn) mean += v / static_cast<double>(nn.size());
      a[static_cast<std::size_t>(s)] = mean;
      continue;
    }
    const double across = std::hypot(0.5 * w.lattice.ax, w.lattice.ay);
    a[static_cast<std::size_t>(s)] = std::max(w.lattice.ax, across);
  }
  return a;
}

double norm3(const std::array<double, 3>& g) {
  return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}
bool stop_requested() { return g_stop != 0; }
void clear_stop_request() {
  g_stop = 0;
  g_stop_after = 0;
}
void request_stop_after_step(std::uint64_t n) { g_stop_after = n; }

RunStatus run_simulation(const Config& cfg, const RunOptions& opt) {
  const Schedule sch = schedule(cfg);
  const std::string cp_path = checkpoint_path(opt.out_path);
  const std::string resolved = resolved_yaml(cfg);
  const auto t_wall0 = Clock::now();

  Checkpoint cp;  // what the loop keeps: record, profiles, info
  bool resumed = false;
  std::unique_ptr<Simulation> sim;
  double wall_before = 0.0;  // wall time of earlier segments of a resumed run
  if (opt.resume && std::filesystem::exists(cp_path)) {
    cp = read_checkpoint(cp_path);
    if (cp.config_yaml != resolved) {
      throw InputError("--resume: checkpoint " + cp_path +
                       " was written for a different config; valid: the same config file the "
                       "run was started with (or delete the checkpoint to start over)");
    }
    Particles p = std::move(cp.particles);
    sim = std::make_unique<Simulation>(cfg, std::move(p), false);
    sim->set_step(cp.step);
    sim->import_history(cp.history);
    wall_before = cp.info.wall_time_s;
    resumed = true;
  } else {
    if (opt.resume && opt.progress)
      *opt.progress << "chute: --resume: no checkpoint " << cp_path
                    << " yet, starting from the initial state\n";
    Packing pk = initial_state(cfg);
    sim = std::make_unique<Simulation>(cfg, std::move(pk.particles), true, pk.history);
    RunInfo& info = cp.info;
    if (pk.origin) {  // kept in every checkpoint, so a resumed run records it too
      info.initial_file = pk.origin->file;
      info.initial_sha256 = pk.origin->sha256;
      info.initial_time = pk.origin->t;
      info.initial_state = pk.origin->json;
    }
    info.config_yaml = resolved;
    info.seed = cfg.seed;
    info.n_particles = static_cast<std::int64_t>(sim->particles().size());
    info.phi_actual = pk.phi_actual;
    info.dt = cfg.time.dt;
    info.wall_lo = wall_label(cfg, 0);
    info.wall_hi = wall_label(cfg, 1);
    info.wall_lo_params = wall_params_json(cfg, 0);
    info.wall_hi_params = wall_params_json(cfg, 1);
    info.box = {cfg.box.lx, cfg.box.ly, cfg.box.lz};
    info.d = cfg.particles.diameter;
    info.g = norm3(cfg.gravity);
    info.gravity = cfg.gravity;
    info.bumpy_spacing = bumpy_spacing(*sim);
    info.started = utc_now_iso8601();
    cp.config_yaml = resolved;
    cp.profiles = ProfileAccumulator(cfg.box, cfg.output);
    cp.record.z_edges = cp.profiles.z_edges();
    // The run draws no random numbers after the initial state; this is its generator, seeded.
    std::ostringstream rng;
    rng << std::mt19937_64(cfg.seed);
    cp.rng_state = rng.str();
  }
  cp.info.threads = opt.threads;
  cp.info.wall_spheres = wall_spheres(*sim);  // new or resumed: from the walls the run uses
  Simulation& sim_ref = *sim;
  // Read-only: particles() of a const Simulation is the original-order view, without reordering.
  const Simulation& s = sim_ref;
  const double d = cfg.particles.diameter;
  std::size_t next_snap = 0;
  while (next_snap < sch.snapshot_steps.size() && sch.snapshot_steps[next_snap] < s.step_count())
    ++next_snap;
  if (resumed) {
    // Snapshots at the checkpoint's own step were taken before it was written.
    while (next_snap < sch.snapshot_steps.size() && sch.snapshot_steps[next_snap] <= s.step_count())
      ++next_snap;
  }

  // Records of the current step: series row, profile sample and window, snapshot.
  auto record_step = [&]() {
    const std::uint64_t k = s.step_count();
    const double t = s.time();
    if (k % sch.sample_every_steps == 0) {
      cp.record.series.push_back(measure_series(t, s.particles(), cfg.box, cfg.output, d,
                                                s.wall_loads(), s.contacts(), s.max_overlap() / d));
      if (k > 0) cp.profiles.add(s.particles());
    }
    if (k > 0 && k % sch.profile_every_steps == 0)
      cp.record.profiles.push_back(cp.profiles.take_window(t));
    const auto& win = sch.profile_window_steps;
    if (sch.profile_window_every_steps > 0 && k >= win[0] && k <= win[1] &&
        (k - win[0]) % sch.profile_window_every_steps == 0) {
      // one sample, its own window: an accumulator of its own leaves /profiles' sums alone
      ProfileAccumulator one(cfg.box, cfg.output);
      one.add(s.particles());
      cp.record.window_profiles.push_back(one.take_window(t));
    }
    while (next_snap < sch.snapshot_steps.size() && sch.snapshot_steps[next_snap] == k) {
      cp.record.snapshots.push_back(take_snapshot(t, s.particles()));
      ++next_snap;
    }
  };
  auto save_checkpoint = [&]() {
    cp.particles = s.particles();
    cp.history = s.export_history();
    cp.step = s.step_count();
    cp.t = s.time();
    cp.info.wall_time_s = wall_before + seconds_since(t_wall0);
    write_checkpoint(cp_path, cp);
    cp.particles = Particles{};
  };
  if (!resumed) record_step();
  // time.settle: the windows so far (a resumed run judges them again from its stored series).
  std::optional<SettleMonitor> settle;
  if (cfg.time.settle) {
    settle.emplace(cfg, sch);
    if (resumed) settle->replay(s.step_count(), cp.record.series);
  }
  const std::uint64_t last_step = sch.last_step;

  const std::uint64_t first = s.step_count();
  const auto seg0 = Clock::now();
  auto last_cp = Clock::now();
  auto last_progress = Clock::now();
  const double progress_every = opt.progress_tty ? 1.0 : 10.0;
  const double t_end = static_cast<double>(last_step) * cfg.time.dt;
  auto report = [&](bool final_line) {
    if (!opt.progress) return;
    const double el = seconds_since(seg0);
    const double rate = el > 0.0 ? static_cast<double>(s.step_count() - first) / el : 0.0;
    const double left = rate > 0.0 ? static_cast<double>(last_step - s.step_count()) / rate : -1.0;
    std::ostringstream o;
    o << std::setprecision(4) << "chute: t = " << s.time() << " / " << t_end << " s (" << std::fixed
      << std::setprecision(1)
      << 100.0 * static_cast<double>(s.step_count()) /
             static_cast<double>(std::max<std::uint64_t>(1, last_step))
      << " %), " << std::setprecision(0) << rate << " steps/s, ETA " << hms(left) << ", contacts "
      << s.contacts();
    if (opt.progress_tty)
      *opt.progress << '\r' << o.str() << "\033[K" << (final_line ? "\n" : "") << std::flush;
    else
      *opt.progress << o.str() << '\n' << std::flush;
  };

  // Steps until the next one at which this loop has something to do: a record, the checkpoint
  // and progress check (every 64 steps), the test hook's stop, the end. The engine takes them in
  // one call, which keeps its threads in one parallel region.
  auto steps_to_next_event = [&]() {
    const std::uint64_t k = s.step_count();
    auto after_k = [k](std::uint64_t every) { return (k / every + 1) * every; };
    std::uint64_t next = std::min({last_step, after_k(64), after_k(sch.sample_every_steps),
                                   after_k(sch.profile_every_steps)});
    if (settle) next = std::min(next, settle->next_boundary(k));
    if (sch.profile_window_every_steps > 0 && k < sch.profile_window_steps[1]) {
      const std::uint64_t k0 = sch.profile_window_steps[0], every = sch.profile_window_every_steps;
      next = std::min(next, k < k0 ? k0 : k0 + ((k - k0) / every + 1) * every);
    }
    if (next_snap < sch.snapshot_steps.size()) next = std::min(next, sch.snapshot_steps[next_snap]);
    const std::uint64_t stop_at = g_stop_after.load();
    if (stop_at > k) next = std::min(next, stop_at);
    return next > k ? next - k : std::uint64_t{1};
  };

  while (s.step_count() < last_step) {
    sim_ref.advance(steps_to_next_event());
    record_step();
    if (settle && settle->is_boundary(s.step_count()) &&
        settle->at_boundary(s.step_count(), cp.record.series))
      break;
    if (!s.warnings.empty() && opt.progress) {
      if (opt.progress_tty) *opt.progress << '\n';
      for (const auto& w : s.warnings) *opt.progress << "chute: " << w << '\n';
      s.warnings.clear();
    }
    const std::uint64_t after = g_stop_after.load();
    if (stop_requested() || (after != 0 && s.step_count() >= after)) {
      save_checkpoint();
      if (opt.progress) {
        report(true);
        *opt.progress << "chute: stopped by a signal at step " << s.step_count()
                      << "; checkpoint written to " << cp_path << " (continue with --resume)\n";
      }
      return RunStatus::signalled;
    }
    if ((s.step_count() & 63u) == 0) {
      if (seconds_since(last_cp) >= cfg.output.checkpoint_every) {
        save_checkpoint();
        last_cp = Clock::now();
      }
      if (seconds_since(last_progress) >= progress_every) {
        report(false);
        last_progress = Clock::now();
      }
    }
  }
  report(true);
  if (settle) {
    cp.info.settle = settle->json(s.time());
    if (opt.progress)
      *opt.progress << "chute: " << (settle->settled() ? "settled" : "unsettled") << " ("
                    << settle->reason() << ") at t = " << s.time() << " s, last window "
                    << settle->windows().back().regime << "\n";
  }
  cp.info.finished = utc_now_iso8601();
  cp.info.wall_time_s = wall_before + seconds_since(t_wall0);
  write_run_file(opt.out_path, cp.info, cp.record);
  std::error_code ec;
  std::filesystem::remove(cp_path, ec);  // the run file now holds everything
  return RunStatus::done;
}

}  // namespace chutewave
