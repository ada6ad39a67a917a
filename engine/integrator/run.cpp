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

namespace {

// What a run segment starts from: a new initial state, or the checkpoint it resumes.
struct Start {
  Checkpoint cp;  // what the loop keeps: record, profiles, info
  std::unique_ptr<Simulation> sim;
  bool resumed = false;
  double wall_before = 0.0;  // wall time of earlier segments of a resumed run
};

Start resume_from_checkpoint(const Config& cfg, const std::string& cp_path,
                             const std::string& resolved) {
  Start st;
  st.cp = read_checkpoint(cp_path);
  if (st.cp.config_yaml != resolved) {
    throw InputError("--resume: checkpoint " + cp_path +
                     " was written for a different config; valid: the same config file the "
                     "run was started with (or delete the checkpoint to start over)");
  }
  Particles p = std::move(st.cp.particles);
  st.sim = std::make_unique<Simulation>(cfg, std::move(p), false);
  st.sim->set_step(st.cp.step);
  st.sim->import_history(st.cp.history);
  st.wall_before = st.cp.info.wall_time_s;
  st.resumed = true;
  return st;
}

Start start_from_initial_state(const Config& cfg, const std::string& resolved) {
  Start st;
  Packing pk = initial_state(cfg);
  st.sim = std::make_unique<Simulation>(cfg, std::move(pk.particles), true, pk.history);
  Checkpoint& cp = st.cp;
  RunInfo& info = cp.info;
  if (pk.origin) {  // kept in every checkpoint, so a resumed run records it too
    info.initial_file = pk.origin->file;
    info.initial_sha256 = pk.origin->sha256;
    info.initial_time = pk.origin->t;
    info.initial_state = pk.origin->json;
  }
  info.config_yaml = resolved;
  info.seed = cfg.seed;
  info.n_particles = static_cast<std::int64_t>(st.sim->particles().size());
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
  info.bumpy_spacing = bumpy_spacing(*st.sim);
  info.started = utc_now_iso8601();
  cp.config_yaml = resolved;
  cp.profiles = ProfileAccumulator(cfg.box, cfg.output);
  cp.record.z_edges = cp.profiles.z_edges();
  // The run draws no random numbers after the initial state; this is its generator, seeded.
  std::ostringstream rng;
  rng << std::mt19937_64(cfg.seed);
  cp.rng_state = rng.str();
  return st;
}

// The checkpoint when --resume finds one, else the initial state.
Start start_run(const Config& cfg, const RunOptions& opt, const std::string& cp_path) {
  const std::string resolved = resolved_yaml(cfg);
  Start st;
  if (opt.resume && std::filesystem::exists(cp_path)) {
    st = resume_from_checkpoint(cfg, cp_path, resolved);
  } else {
    if (opt.resume && opt.progress)
      *opt.progress << "chute: --resume: no checkpoint " << cp_path
                    << " yet, starting from the initial state\n";
    st = start_from_initial_state(cfg, resolved);
  }
  st.cp.info.threads = opt.threads;
  st.cp.info.wall_spheres = wall_spheres(*st.sim);  // new or resumed: from the walls the run uses
  return st;
}

// The records of a run at its current step: series row, profile sample and window, snapshot.
class Recorder {
 public:
  Recorder(const Config& cfg, const Schedule& sch, std::uint64_t step, bool resumed)
      : cfg_(cfg), sch_(sch) {
    const auto& snaps = sch.snapshot_steps;
    while (next_snap_ < snaps.size() && snaps[next_snap_] < step) ++next_snap_;
    // Snapshots at the checkpoint's own step were taken before it was written.
    if (resumed)
      while (next_snap_ < snaps.size() && snaps[next_snap_] <= step) ++next_snap_;
  }

  // s is const: particles() of a const Simulation is the original-order view.
  void record(const Simulation& s, Checkpoint& cp) {
    const std::uint64_t k = s.step_count();
    const double t = s.time();
    const double d = cfg_.particles.diameter;
    if (k % sch_.sample_every_steps == 0) {
      cp.record.series.push_back(measure_series(t, s.particles(), cfg_.box, cfg_.output, d,
                                                s.wall_loads(), s.contacts(), s.max_overlap() / d));
      if (k > 0) cp.profiles.add(s.particles());
    }
    if (k > 0 && k % sch_.profile_every_steps == 0)
      cp.record.profiles.push_back(cp.profiles.take_window(t));
    const auto& win = sch_.profile_window_steps;
    if (sch_.profile_window_every_steps > 0 && k >= win[0] && k <= win[1] &&
        (k - win[0]) % sch_.profile_window_every_steps == 0) {
      // one sample, its own window: an accumulator of its own leaves /profiles' sums alone
      ProfileAccumulator one(cfg_.box, cfg_.output);
      one.add(s.particles());
      cp.record.window_profiles.push_back(one.take_window(t));
    }
    while (next_snap_ < sch_.snapshot_steps.size() && sch_.snapshot_steps[next_snap_] == k) {
      cp.record.snapshots.push_back(take_snapshot(t, s.particles()));
      ++next_snap_;
    }
  }

  // The step of the next snapshot still to take, if any.
  std::optional<std::uint64_t> next_snapshot_step() const {
    if (next_snap_ < sch_.snapshot_steps.size()) return sch_.snapshot_steps[next_snap_];
    return std::nullopt;
  }

 private:
  const Config& cfg_;
  const Schedule& sch_;
  std::size_t next_snap_ = 0;
};

// time.settle: the checks so far (a resumed run makes them again from its stored series).
std::optional<SettleMonitor> start_settle(const Config& cfg, const Schedule& sch,
                                          std::uint64_t step, bool resumed,
                                          const std::vector<SeriesRow>& series) {
  std::optional<SettleMonitor> settle;
  if (cfg.time.settle) {
    settle.emplace(cfg, sch);
    if (resumed) settle->replay(step, series);
  }
  return settle;
}

// Steps until the next one at which the loop has something to do: a record, the checkpoint
// and progress check (every 64 steps), the test hook's stop, the end. The engine takes them in
// one call, which keeps its threads in one parallel region.
std::uint64_t steps_to_next_event(std::uint64_t k, const Schedule& sch, const Recorder& rec,
                                  const std::optional<SettleMonitor>& settle) {
  auto after_k = [k](std::uint64_t every) { return (k / every + 1) * every; };
  std::uint64_t next = std::min({sch.last_step, after_k(64), after_k(sch.sample_every_steps),
                                 after_k(sch.profile_every_steps)});
  if (settle) next = std::min(next, settle->next_boundary(k));
  if (sch.profile_window_every_steps > 0 && k < sch.profile_window_steps[1]) {
    const std::uint64_t k0 = sch.profile_window_steps[0], every = sch.profile_window_every_steps;
    next = std::min(next, k < k0 ? k0 : k0 + ((k - k0) / every + 1) * every);
  }
  if (const auto snap = rec.next_snapshot_step()) next = std::min(next, *snap);
  const std::uint64_t stop_at = g_stop_after.load();
  if (stop_at > k) next = std::min(next, stop_at);
  return next > k ? next - k : std::uint64_t{1};
}

// The progress line (time, percent, rate, ETA, contacts) of this segment of the run.
class Progress {
 public:
  Progress(const RunOptions& opt, const Simulation& s, std::uint64_t last_step, double dt)
      : opt_(opt),
        s_(s),
        first_(s.step_count()),
        last_step_(last_step),
        t_end_(static_cast<double>(last_step) * dt),
        every_(opt.progress_tty ? 1.0 : 10.0) {}

  void report(bool final_line) const {
    if (!opt_.progress) return;
    const double el = seconds_since(seg0_);
    const double rate = el > 0.0 ? static_cast<double>(s_.step_count() - first_) / el : 0.0;
    const double left =
        rate > 0.0 ? static_cast<double>(last_step_ - s_.step_count()) / rate : -1.0;
    std::ostringstream o;
    o << std::setprecision(4) << "chute: t = " << s_.time() << " / " << t_end_ << " s ("
      << std::fixed << std::setprecision(1)
      << 100.0 * static_cast<double>(s_.step_count()) /
             static_cast<double>(std::max<std::uint64_t>(1, last_step_))
      << " %), " << std::setprecision(0) << rate << " steps/s, ETA " << hms(left) << ", contacts "
      << s_.contacts();
    if (opt_.progress_tty)
      *opt_.progress << '\r' << o.str() << "\033[K" << (final_line ? "\n" : "") << std::flush;
    else
      *opt_.progress << o.str() << '\n' << std::flush;
  }

  // A line every second on a terminal, every 10 s otherwise.
  void report_if_due() {
    if (seconds_since(last_) < every_) return;
    report(false);
    last_ = Clock::now();
  }

 private:
  const RunOptions& opt_;
  const Simulation& s_;
  std::uint64_t first_, last_step_;
  double t_end_, every_;
  Clock::time_point seg0_ = Clock::now(), last_ = seg0_;
};

// The engine's warnings since the last call, on the progress stream.
void print_warnings(const Simulation& s, const RunOptions& opt) {
  if (s.warnings.empty() || !opt.progress) return;
  if (opt.progress_tty) *opt.progress << '\n';
  for (const auto& w : s.warnings) *opt.progress << "chute: " << w << '\n';
  s.warnings.clear();
}

// The checkpoint of the current step. The particles are copied for the write only: the loop
// keeps none of its own.
void save_checkpoint(Checkpoint& cp, const Simulation& s, const std::string& cp_path,
                     double wall_time_s) {
  cp.particles = s.particles();
  cp.history = s.export_history();
  cp.step = s.step_count();
  cp.t = s.time();
  cp.info.wall_time_s = wall_time_s;
  write_checkpoint(cp_path, cp);
  cp.particles = Particles{};
}

// SIGTERM/SIGINT, or the test hook's step reached.
bool stop_due(std::uint64_t step) {
  const std::uint64_t after = g_stop_after.load();
  return stop_requested() || (after != 0 && step >= after);
}

void report_stop(const Progress& progress, const RunOptions& opt, std::uint64_t step,
                 const std::string& cp_path) {
  if (!opt.progress) return;
  progress.report(true);
  *opt.progress << "chute: stopped by a signal at step " << step << "; checkpoint written to "
                << cp_path << " (continue with --resume)\n";
}

// The settle record, the run file, and the checkpoint gone (the run file holds everything).
void finish_run(Checkpoint& cp, const Simulation& s, const std::optional<SettleMonitor>& settle,
                const RunOptions& opt, const std::string& cp_path, double wall_time_s) {
  if (settle) {
    cp.info.settle = settle->json(s.time());
    if (opt.progress)
      *opt.progress << "chute: " << (settle->settled() ? "settled" : "unsettled") << " ("
                    << settle->reason() << ") at t = " << s.time() << " s, "
                    << (settle->checks().back().decided ? "decided " : "best estimate ")
                    << settle->checks().back().regime << "\n";
  }
  cp.info.finished = utc_now_iso8601();
  cp.info.wall_time_s = wall_time_s;
  write_run_file(opt.out_path, cp.info, cp.record);
  std::error_code ec;
  std::filesystem::remove(cp_path, ec);
}

}  // namespace

RunStatus run_simulation(const Config& cfg, const RunOptions& opt) {
  const Schedule sch = schedule(cfg);
  const std::string cp_path = checkpoint_path(opt.out_path);
  const auto t_wall0 = Clock::now();
  Start st = start_run(cfg, opt, cp_path);
  Checkpoint& cp = st.cp;
  const auto wall_time = [&] { return st.wall_before + seconds_since(t_wall0); };
  // Read-only: particles() of a const Simulation is the original-order view, without reordering.
  const Simulation& s = *st.sim;

  Recorder recorder(cfg, sch, s.step_count(), st.resumed);
  if (!st.resumed) recorder.record(s, cp);
  std::optional<SettleMonitor> settle =
      start_settle(cfg, sch, s.step_count(), st.resumed, cp.record.series);
  Progress progress(opt, s, sch.last_step, cfg.time.dt);
  auto last_cp = Clock::now();

  while (s.step_count() < sch.last_step) {
    st.sim->advance(steps_to_next_event(s.step_count(), sch, recorder, settle));
    recorder.record(s, cp);
    if (settle && settle->is_boundary(s.step_count()) &&
        settle->at_boundary(s.step_count(), cp.record.series))
      break;
    print_warnings(s, opt);
    if (stop_due(s.step_count())) {
      save_checkpoint(cp, s, cp_path, wall_time());
      report_stop(progress, opt, s.step_count(), cp_path);
      return RunStatus::signalled;
    }
    if ((s.step_count() & 63u) == 0) {
      if (seconds_since(last_cp) >= cfg.output.checkpoint_every) {
        save_checkpoint(cp, s, cp_path, wall_time());
        last_cp = Clock::now();
      }
      progress.report_if_due();
    }
  }
  progress.report(true);
  finish_run(cp, s, settle, opt, cp_path, wall_time());
  return RunStatus::done;
}

}  // namespace chutewave
