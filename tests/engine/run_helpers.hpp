#pragma once
// Shared by the engine tests that run whole simulations: a scratch directory per test, and a
// run that can be stopped after a given step (as a signal would) or resumed.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>

#include "config/config.hpp"
#include "integrator/simulation.hpp"

namespace chutewave::testing {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix) {
    // A parameterised test's name ("Name/0") would make a parent directory left behind.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path =
        std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

// Threads on even for a small system (the engine runs it serially by default); the thread
// count and the threshold are restored when the guard goes out of scope.
struct ThreadGuard {
  int saved = omp_get_max_threads();
  std::size_t min = tuning::parallel_min_particles;
  ThreadGuard() { tuning::parallel_min_particles = 0; }
  ~ThreadGuard() {
    omp_set_num_threads(saved);
    tuning::parallel_min_particles = min;
  }
  ThreadGuard(const ThreadGuard&) = delete;
  ThreadGuard& operator=(const ThreadGuard&) = delete;
};

// stop_after > 0 stops the run after that step with a checkpoint, as SIGTERM would.
inline RunStatus run_until(const Config& c, const std::filesystem::path& out,
                           std::uint64_t stop_after = 0, bool resume = false) {
  RunOptions o;
  o.out_path = out.string();
  o.resume = resume;
  clear_stop_request();
  request_stop_after_step(stop_after);
  const RunStatus st = run_simulation(c, o);
  clear_stop_request();
  return st;
}

}  // namespace chutewave::testing
