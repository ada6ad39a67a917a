// Config parsing, validation, derived constants and the resolved YAML round trip.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "config/schedule.hpp"
#include "config_errors.hpp"
#include "contact/head_on_collision.hpp"

namespace cw = chutewave;

namespace {

using chutewave::testing::error_of;

const std::string base = "particles: {phi: 0.35}\n";

}  // namespace

TEST(ConfigParse, MinimalConfigTakesTheDesignDefaults) {
  const cw::Config c = cw::parse_config(base, "run.yaml");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.box.lx, 0.05);
  EXPECT_EQ(c.walls.lo, cw::WallKind::flat_rough);
  EXPECT_EQ(c.walls.hi, cw::WallKind::bumpy_smooth);
  EXPECT_EQ(c.particles.diameter, 0.002);
  EXPECT_EQ(c.particles.polydispersity, 0.10);
  EXPECT_EQ(c.particles.density, 2500.0);
  EXPECT_EQ(*c.particles.phi, 0.35);
  EXPECT_EQ(c.contact.kappa_n, 1.57e6);
  EXPECT_EQ(c.contact.gamma_t, 0.326);
  EXPECT_EQ(c.gravity[1], -9.81);
  EXPECT_EQ(c.time.dt, 1.0e-6);
  EXPECT_EQ(c.output.profile_bins, 25);
  EXPECT_EQ(c.output.snapshots, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(c.source_yaml, base);
}

TEST(ConfigParse, DesignExampleParses) {
  const std::string yaml = R"(seed: 7
box: {lx: 0.05, ly: 0.04, lz: 0.03}
walls: {lo: bumpy-smooth, hi: flat-rough}
particles:
  diameter: 0.002
  polydispersity: 0.10
  density: 2500
  phi: 0.35
  release_speed: 0.01
contact: {kappa_n: 1.57e6, kappa_t: 2.06e6, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
bumpy: {diameter: 0.002, spacing: 0.002}
gravity: [0, -9.81, 0]
time: {dt: 1.0e-6, t_end: 0.2}
output:
  sample_every: 1.0e-3
  wall_layer: 0.004
  profile_bins: 10
  profile_every: 0.1
  snapshots: [0.0, 0.1]
  checkpoint_every: 300
)";
  const cw::Config c = cw::parse_config(yaml, "run.yaml");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.box.ly, 0.04);
  EXPECT_EQ(c.box.lz, 0.03);
  EXPECT_EQ(c.walls.lo, cw::WallKind::bumpy_smooth);
  EXPECT_EQ(c.walls.hi, cw::WallKind::flat_rough);
  EXPECT_EQ(c.time.t_end, 0.2);
  EXPECT_EQ(c.output.profile_bins, 10);
  EXPECT_EQ(c.output.snapshots, (std::vector<double>{0.0, 0.1}));
}

TEST(ConfigParse, DefaultSnapshotsFollowTEnd) {
  const cw::Config c = cw::parse_config(base + "time: {t_end: 0.02}\n", "run.yaml");
  EXPECT_EQ(c.output.snapshots, (std::vector<double>{0.0, 0.01, 0.02}));
}

TEST(ConfigErrors, MalformedYamlNamesFileAndLine) {
  const std::string msg = error_of("seed: 1\nbox: {lx: 0.05,\n  ly: [\n", "bad.yaml");
  EXPECT_MENTIONS(msg, "bad.yaml:");
  EXPECT_MENTIONS(msg, "malformed YAML");
  // The line number yaml-cpp reports is on line 2 or later, never missing.
  EXPECT_TRUE(msg.find("bad.yaml:2:") != std::string::npos ||
              msg.find("bad.yaml:3:") != std::string::npos ||
              msg.find("bad.yaml:4:") != std::string::npos)
      << msg;
  EXPECT_MENTIONS(error_of("a: [1, 2\n", "x.yaml"), "x.yaml:");
  EXPECT_MENTIONS(error_of("\t- : :\n  ]]]\n", "x.yaml"), "x.yaml");
}

TEST(ConfigErrors, UnknownKeysNameTheDottedKeyAndTheValidOnes) {
  std::string msg = error_of(base + "sead: 3\n");
  EXPECT_MENTIONS(msg, "unknown key 'sead'");
  EXPECT_MENTIONS(msg, "seed, box, walls, particles");
  EXPECT_MENTIONS(msg, "run.yaml:2:1");

  msg = error_of("particles: {phi: 0.3, diamter: 0.002}\n");
  EXPECT_MENTIONS(msg, "particles.diamter");
  EXPECT_MENTIONS(msg, "valid keys in particles: diameter, polydispersity, density, phi");

  msg = error_of(base + "output: {snapshot: [0]}\n");
  EXPECT_MENTIONS(msg, "output.snapshot'");
  EXPECT_MENTIONS(msg, "snapshots");

  msg = error_of("particles: {initial: {file: a.csv, format: csv}}\n");
  EXPECT_MENTIONS(msg, "particles.initial.format");
}

TEST(ConfigErrors, DuplicateKeysAndSeveralDocumentsAreRefused) {
  EXPECT_MENTIONS(error_of(base + "seed: 1\nseed: 2\n"), "seed: duplicate key");
  EXPECT_MENTIONS(error_of(base + "---\nseed: 2\n"), "2 YAML documents");
}

TEST(ConfigErrors, WrongTypesNameKeyAndExpectedType) {
  std::string msg = error_of(base + "box: {lx: abc}\n");
  EXPECT_MENTIONS(msg, "box.lx");
  EXPECT_MENTIONS(msg, "expected a number");
  EXPECT_MENTIONS(msg, "'abc'");

  msg = error_of(base + "box: {lx: \"0.05\"}\n");
  EXPECT_MENTIONS(msg, "box.lx");
  EXPECT_MENTIONS(msg, "the string");

  EXPECT_MENTIONS(error_of(base + "box: [0.05, 0.05, 0.05]\n"), "box: expected a mapping");
  EXPECT_MENTIONS(error_of(base + "gravity: 9.81\n"), "gravity: expected a sequence");
  EXPECT_MENTIONS(error_of(base + "gravity: [0, -9.81]\n"), "expected 3 components");
  EXPECT_MENTIONS(error_of(base + "gravity: [0, x, 0]\n"), "gravity[1]");
  EXPECT_MENTIONS(error_of(base + "seed: -1\n"), "seed: expected an integer in 0 ..");
  EXPECT_MENTIONS(error_of(base + "seed: 1.5\n"), "seed: expected an integer");
  EXPECT_MENTIONS(error_of(base + "seed: 99999999999999999999999\n"), "seed: expected an integer");
  EXPECT_MENTIONS(error_of(base + "output: {profile_bins: 2.5}\n"), "output.profile_bins");
  EXPECT_MENTIONS(error_of(base + "time: {dt: inf}\n"), "time.dt: expected a finite number");
  EXPECT_MENTIONS(error_of(base + "time: {dt: ~}\n"), "time.dt: expected a number (s), got null");
  EXPECT_MENTIONS(error_of(base + "output: {snapshots: 0.5}\n"),
                  "output.snapshots: expected a sequence");

  msg = error_of(base + "walls: {lo: rough}\n");
  EXPECT_MENTIONS(msg, "walls.lo");
  EXPECT_MENTIONS(msg, "flat-rough, bumpy-smooth");
  EXPECT_MENTIONS(error_of("particles: {initial: a.csv}\n"),
                  "particles.initial: expected a mapping");
  EXPECT_MENTIONS(error_of("[1, 2]\n"), "expected a mapping with keys seed, box");
}

TEST(ConfigErrors, OutOfRangeValuesNameKeyValueAndRange) {
  std::string msg = error_of("particles: {phi: 0.9}\n");
  EXPECT_MENTIONS(msg, "particles.phi = 0.9 is out of range");
  EXPECT_MENTIONS(msg, "0 < particles.phi < 0.74048");

  EXPECT_MENTIONS(error_of("particles: {phi: 0.3, diameter: -0.002}\n"),
                  "particles.diameter = -0.002 is out of range; valid: particles.diameter > 0");
  EXPECT_MENTIONS(error_of("particles: {phi: 0.3, polydispersity: 1.5}\n"),
                  "0 <= particles.polydispersity < 1");
  EXPECT_MENTIONS(error_of(base + "box: {lx: 0.005}\n"), "box.lx = 0.005 is out of range");
  EXPECT_MENTIONS(error_of(base + "box: {lz: 0.002}\n"), "box.lz = 0.002 is out of range");
  EXPECT_MENTIONS(error_of(base + "output: {wall_layer: 0.03}\n"), "output.wall_layer = 0.03");
  EXPECT_MENTIONS(error_of(base + "output: {profile_bins: 0}\n"), "output.profile_bins = 0");
  EXPECT_MENTIONS(error_of(base + "contact: {mu: -0.1}\n"), "contact.mu = -0.1");
  EXPECT_MENTIONS(error_of(base + "contact: {kappa_n: 0}\n"), "contact.kappa_n = 0");
  EXPECT_MENTIONS(error_of(base + "contact: {gamma_n: 1.0e4}\n"), "contact.gamma_n");
  EXPECT_MENTIONS(error_of(base + "output: {snapshots: [0.0, 2.0]}\n"), "output.snapshots[1] = 2");
  EXPECT_MENTIONS(error_of(base + "output: {snapshots: [0.5, 0.1]}\n"), "output.snapshots[1]");
  EXPECT_MENTIONS(error_of(base + "output: {profile_every: 0.0015}\n"),
                  "output.profile_every = 0.0015 is not a whole number of samples");
  EXPECT_MENTIONS(error_of(base + "output: {sample_every: 1.0e-8}\n"),
                  "output.sample_every = 1e-08 is shorter than one step");
  EXPECT_MENTIONS(error_of("particles: {phi: 0.3}\nbox: {lx: 5, ly: 5, lz: 5}\n"), "at most 5e6");
  EXPECT_MENTIONS(error_of("particles: {initial: {file: p.txt}}\n"), "particles.initial.file");
}

TEST(ConfigErrors, PhiAndInitialFileAreExclusiveAndOneIsRequired) {
  EXPECT_MENTIONS(error_of("particles: {phi: 0.3, initial: {file: p.csv}}\n"),
                  "particles.phi and particles.initial.file are both given");
  EXPECT_MENTIONS(error_of("seed: 3\n"), "particles.phi is missing");
  EXPECT_MENTIONS(error_of(""), "particles.phi is missing");
  EXPECT_EQ(error_of("particles: {initial: {file: p.csv}}\n"), "");
}

TEST(ConfigErrors, TimeStepAboveATenthOfTheContactTimeIsRefused) {
  // t_c(1 m/s) = 83.8 us for the table-1 constants, so the limit is 8.38 us.
  const std::string msg = error_of(base + "time: {dt: 1.0e-5}\n");
  EXPECT_MENTIONS(msg, "time.dt = 1e-05");
  EXPECT_MENTIONS(msg, "above t_c(1 m/s)/10 (t_c = 8.38e-05 s");
  EXPECT_MENTIONS(msg, "valid: 0 < time.dt <= 8.379e-06 s");
  // The limit printed is itself accepted.
  EXPECT_EQ(error_of(base + "time: {dt: 8.379e-06, t_end: 0.008379}\noutput: {sample_every: "
                            "8.379e-04, profile_every: 8.379e-03, snapshots: []}\n"),
            "");
  EXPECT_EQ(error_of(base + "time: {dt: 8.0e-6, t_end: 0.008}\noutput: {sample_every: 8.0e-4, "
                            "profile_every: 8.0e-3}\n"),
            "");
  // Softer particles contact longer: the same dt is fine once kappa_n is 100 times smaller.
  EXPECT_EQ(error_of(base + "time: {dt: 1.0e-5}\ncontact: {kappa_n: 1.57e4}\n"), "");
}

TEST(ConfigErrors, AnyBytesGiveAnInputErrorNeverACrash) {
  const std::string valid = R"(seed: 1
box: {lx: 0.05, ly: 0.05, lz: 0.05}
walls: {lo: flat-rough, hi: bumpy-smooth}
particles: {diameter: 0.002, polydispersity: 0.1, density: 2500, phi: 0.35, release_speed: 0.01}
contact: {kappa_n: 1.57e6, kappa_t: 2.06e6, gamma_n: 0.285, gamma_t: 0.326, mu: 0.5}
time: {dt: 1.0e-6, t_end: 1.0}
output: {sample_every: 1.0e-3, profile_every: 0.1, snapshots: [0.0, 0.5, 1.0]}
)";
  std::mt19937_64 rng(12345);
  const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \n\t0123456789.eE+abcxyz~?";
  int accepted = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string text = valid;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0:
          text.erase(at, 1 + rng() % 8);
          break;
        case 1:
          text.insert(at, 1, alphabet[rng() % alphabet.size()]);
          break;
        case 2:
          text[at] = static_cast<char>(rng() % 256);
          break;
        default:
          text.resize(at);
          break;
      }
    }
    if (k % 10 == 0) {
      text.clear();
      for (int b = 0; b < 200; ++b) text += static_cast<char>(rng() % 256);
    }
    if (k == 1) text = std::string(5000, '[');
    if (k == 2) text = "a: &x [1]\nb: *x\n" + std::string(3000, '{');
    try {
      cw::parse_config(text, "fuzz.yaml");
      ++accepted;
    } catch (const cw::InputError& e) {
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind("fuzz.yaml", 0), 0u) << "message must start with the file: " << msg;
      ++refused;
    } catch (const std::exception& e) {
      FAIL() << "not an InputError: " << e.what() << "\ninput:\n" << text;
    }
  }
  EXPECT_GT(refused, 1000);
  EXPECT_GT(accepted, 10);  // some mutations (comments, spaces) leave a valid config
}

TEST(ConfigResolved, RoundTripIsExactForAwkwardValues) {
  cw::Config c;
  c.seed = 18446744073709551615ull;
  c.box = {0.1 + 0.2, 1.0 / 30.0, 0.05};
  c.walls = {cw::WallKind::bumpy_smooth, cw::WallKind::flat_rough};
  c.particles.diameter = 2.0e-3 / 3.0;
  c.particles.polydispersity = 0.0;
  c.particles.density = 2650.0;
  c.particles.initial_file = "dir with space/\"quoted\" \\ name.csv";
  c.particles.release_speed = 0.0;
  c.contact = {1.57e6, 2.06e6, 0.285, 1.0 / 7.0, 0.5};
  c.bumpy = {0.0021, 0.0022};
  c.gravity = {-0.0, -9.81, 1e-300};
  // settle: checks every 81 samples (the classifier needs 32), max = t_end + 2 windows
  c.time = {1.0e-7, 0.001, cw::SettleSpec{0.008, 0.017, 0.15}};
  c.analysis = cw::analysis::AnalysisConfig{};
  c.analysis->accel_slope = 0.07;
  c.analysis->block = 0.002;
  c.analysis->min_blocks = 4;
  c.analysis->min_n_eff = 12.5;
  c.analysis->window = cw::analysis::WindowFunction::blackman;
  c.output.sample_every = 1.0e-4;
  c.output.profile_every = 5.0e-4;
  c.output.wall_layer = 0.004;
  c.output.profile_bins = 7;
  c.output.snapshots = {0.0, 1.0 / 3.0 * 1e-3, 0.001};
  c.output.checkpoint_every = 12.5;
  cw::validate(c);
  const std::string text = cw::resolved_yaml(c);
  const cw::Config back = cw::parse_config(text, "resolved.yaml");
  EXPECT_TRUE(cw::same_settings(c, back)) << text;
  EXPECT_EQ(std::signbit(back.gravity[0]), true);
  EXPECT_EQ(back.seed, 18446744073709551615ull);
  EXPECT_EQ(cw::resolved_yaml(back), text);
  EXPECT_EQ(*back.particles.initial_file, *c.particles.initial_file);
}

TEST(ConfigResolved, EveryKeyIsWrittenAndFloatsLookLikeFloats) {
  const cw::Config c = cw::parse_config(base, "run.yaml");
  const std::string text = cw::resolved_yaml(c);
  for (const char* key : {"seed:",
                          "lx:",
                          "ly:",
                          "lz:",
                          "lo: flat-rough",
                          "hi: bumpy-smooth",
                          "diameter:",
                          "polydispersity:",
                          "density:",
                          "phi:",
                          "release_speed:",
                          "kappa_n: 1570000.0",
                          "kappa_t:",
                          "gamma_n: 0.285",
                          "gamma_t:",
                          "mu:",
                          "spacing:",
                          "gravity: [0.0, -9.81, 0.0]",
                          "dt: 1.0e-06",
                          "t_end: 1.0",
                          "sample_every: 0.001",
                          "wall_layer: 0.004",
                          "profile_bins: 25",
                          "profile_every: 0.1",
                          "snapshots: [0.0, 0.5, 1.0]",
                          "checkpoint_every: 300.0"}) {
    EXPECT_NE(text.find(key), std::string::npos) << "missing '" << key << "' in\n" << text;
  }
  EXPECT_TRUE(cw::same_settings(cw::parse_config(text, "r.yaml"), c));
}

// Independent reference for derive(): the same ODE by velocity Verlet with a step of a millionth
// of the contact time; velocity-dependent force handled by iterating the half step.
struct Reference {
  double duration, restitution;
};
Reference verlet_collision(double m_eff, double kn, double gn, double v0) {
  const double h = 1e-6 * 3.0 * std::pow(m_eff * m_eff / (kn * kn * v0), 0.2);
  const auto force = [&](double d, double v) {
    return d > 0.0 ? std::max(0.0, kn * std::pow(d, 1.5) + gn * std::pow(d, 0.25) * v) : 0.0;
  };
  double d = 0.0, v = v0, a = 0.0, t = 0.0;
  while (true) {
    const double vh = v + 0.5 * h * a;
    const double dn = d + h * vh;
    double vn = vh;
    for (int k = 0; k < 3; ++k) vn = vh - 0.5 * h * force(dn, vn) / m_eff;
    if (dn <= 0.0 && t > 0.0) {
      const double f = d / (d - dn);
      return {t + f * h, -(v + f * (vn - v)) / v0};
    }
    a = -force(dn, vn) / m_eff;
    d = dn;
    v = vn;
    t += h;
  }
}

TEST(ConfigDerive, ContactTimeAndRestitutionMatchAnIndependentIntegration) {
  const cw::Config c = cw::parse_config(base, "run.yaml");
  const cw::Derived dv = cw::derive(c);
  const double m = 2500.0 * std::numbers::pi / 6.0 * std::pow(0.002, 3);
  EXPECT_NEAR(dv.particle_mass, m, 1e-12 * m);
  const Reference r1 = verlet_collision(0.5 * m, 1.57e6, 0.285, 1.0);
  const Reference r10 = verlet_collision(0.5 * m, 1.57e6, 0.285, 10.0);
  EXPECT_NEAR(dv.t_contact_1ms, r1.duration, 1e-4 * r1.duration);
  EXPECT_NEAR(dv.t_contact_10ms, r10.duration, 1e-4 * r10.duration);
  EXPECT_NEAR(dv.restitution, r10.restitution, 1e-4);
  EXPECT_NEAR(cw::head_on_collision(0.5 * m, 1.57e6, 0.285, 1.0).restitution, r1.restitution, 1e-4);
  // docs/design.md §2's numbers: t_c = 84 us at 1 m/s, 53 us at 10 m/s, e = 0.87.
  EXPECT_NEAR(dv.t_contact_1ms, 84e-6, 1e-6);
  EXPECT_NEAR(dv.t_contact_10ms, 53e-6, 1e-6);
  EXPECT_NEAR(dv.restitution, 0.873, 0.002);
  EXPECT_NEAR(dv.steps_per_contact_1ms, dv.t_contact_1ms / 1e-6, 1e-9);
  EXPECT_NEAR(dv.steps_per_contact_10ms, dv.t_contact_10ms / 1e-6, 1e-9);
}

TEST(ConfigDerive, UndampedContactIsHertzElastic) {
  // gamma_n = 0: e = 1 and t_c = 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^{5/2})
  // with delta_max = (5 m v^2 / 4 kn)^{2/5}; the integral by the midpoint rule in x = 1 - u^2.
  const double m_eff = 5.0e-6, kn = 1.57e6, v = 2.0;
  double integral = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;
    const double x = 1.0 - u * u;
    integral += 2.0 * u / std::sqrt(1.0 - std::pow(x, 2.5)) / n;
  }
  const double d_max = std::pow(1.25 * m_eff * v * v / kn, 0.4);
  const cw::HeadOnCollision h = cw::head_on_collision(m_eff, kn, 0.0, v);
  EXPECT_NEAR(h.restitution, 1.0, 1e-6);
  EXPECT_NEAR(h.duration, 2.0 * d_max / v * integral, 1e-5 * h.duration);
  EXPECT_NEAR(h.max_overlap, d_max, 1e-6 * d_max);
}

TEST(ConfigSchedule, StepsOfTheRun) {
  const cw::Schedule s = cw::schedule(cw::parse_config(base, "run.yaml"));
  EXPECT_EQ(s.n_steps, 1000000u);
  EXPECT_EQ(s.sample_every_steps, 1000u);
  EXPECT_EQ(s.profile_every_steps, 100000u);
  EXPECT_EQ(s.snapshot_steps, (std::vector<std::uint64_t>{0, 500000, 1000000}));
}

TEST(ConfigProfileWindow, ParsesSchedulesAndRoundTripsOnlyWhereSet) {
  const cw::Config c =
      cw::parse_config(base +
                           "time: {dt: 1.0e-6, t_end: 0.5}\n"
                           "output: {profile_window: [0.1, 0.2], profile_window_every: 0.005}\n",
                       "run.yaml");
  ASSERT_TRUE(c.output.profile_window.has_value());
  EXPECT_EQ(*c.output.profile_window, (std::array<double, 2>{0.1, 0.2}));
  const cw::Schedule s = cw::schedule(c);
  EXPECT_EQ(s.profile_window_steps, (std::array<std::uint64_t, 2>{100000, 200000}));
  EXPECT_EQ(s.profile_window_every_steps, 5000u);
  const std::string y = cw::resolved_yaml(c);
  EXPECT_MENTIONS(y, "profile_window: [0.1, 0.2]");
  EXPECT_TRUE(cw::same_settings(cw::parse_config(y, "resolved"), c));
  EXPECT_FALSE(
      cw::same_settings(cw::parse_config(base + "time: {dt: 1.0e-6, t_end: 0.5}\n", "run.yaml"), c))
      << "the window is a setting: a run with it is not the run without it";
  // without the key the resolved config is the text it always was: no profile_window line
  const cw::Config plain = cw::parse_config(base, "run.yaml");
  EXPECT_FALSE(plain.output.profile_window.has_value());
  EXPECT_EQ(cw::resolved_yaml(plain).find("profile_window"), std::string::npos);
  EXPECT_EQ(cw::schedule(plain).profile_window_every_steps, 0u);
}

TEST(ConfigProfileWindow, BadWindowsNameTheKeyAndTheValidRange) {
  EXPECT_MENTIONS(error_of(base + "output: {profile_window: [0.5, 0.2]}\n"),
                  "output.profile_window = [0.5, 0.2] is not a window of the run; valid: 0 <= t0 < "
                  "t1 <= time.t_end = 1");
  EXPECT_MENTIONS(error_of(base + "output: {profile_window: [0.5, 2.0]}\n"),
                  "output.profile_window = [0.5, 2]");
  EXPECT_MENTIONS(error_of(base + "output: {profile_window: [0.5]}\n"), "output.profile_window");
  EXPECT_MENTIONS(
      error_of(base + "output: {profile_window: [0.1, 0.2], profile_window_every: 0}\n"),
      "output.profile_window_every");
  EXPECT_MENTIONS(
      error_of(base + "output: {profile_window: [0.1, 0.2], profile_window_every: 1.0e-9}\n"),
      "output.profile_window_every = 1e-09 is shorter than one step");
  EXPECT_MENTIONS(error_of(base + "output: {profile_windows: [0.1, 0.2]}\n"), "profile_windows");
}

TEST(ConfigLoad, FileErrorsNameThePathAndRelativeParticleFilesFollowTheConfig) {
  const auto dir = std::filesystem::temp_directory_path() / "chutewave_config_test";
  std::filesystem::create_directories(dir / "sub");
  try {
    cw::load_config((dir / "missing.yaml").string());
    FAIL() << "a missing file must be an InputError";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), (dir / "missing.yaml").string());
  }
  const auto path = dir / "sub" / "run.yaml";
  std::ofstream(path) << "particles: {initial: {file: p.csv}}\n";
  const cw::Config c = cw::load_config(path.string());
  EXPECT_EQ(*c.particles.initial_file, (dir / "sub" / "p.csv").string());
  std::ofstream(path) << "particles: {phi: 0.3}\nbox: {lx: x}\n";
  try {
    cw::load_config(path.string());
    FAIL() << "a bad value must be an InputError";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), path.string() + ":2:");
    EXPECT_MENTIONS(std::string(e.what()), "box.lx");
  }
  std::filesystem::remove_all(dir);
}

TEST(ConfigDescribe, PrintsTheDerivedNumbers) {
  const cw::Config c = cw::parse_config(base, "run.yaml");
  const std::string text = cw::describe(c, cw::derive(c), 10325, 0.350002);
  EXPECT_MENTIONS(text, "N = 10325");
  EXPECT_MENTIONS(text, "phi reached = 0.350002");
  EXPECT_MENTIONS(text, "1.0472e-05 kg");
  EXPECT_MENTIONS(text, "83.8 us at 1 m/s");
  EXPECT_MENTIONS(text, "52.9 us at 10 m/s");
  EXPECT_MENTIONS(text, "restitution:        0.873");
  EXPECT_MENTIONS(text, "83.8 at 1 m/s");
}

TEST(ConfigSettle, ParsesTheRuleAndItsSchedule) {
  const cw::Config c =
      cw::parse_config(base +
                           "time: {dt: 1.0e-6, t_end: 2.0, settle: {window: 0.5, max: 4.0}}\n"
                           "output: {snapshots: [0.0, 3.5]}\nanalysis: {accel_slope: 0.07}\n",
                       "run.yaml");
  ASSERT_TRUE(c.time.settle.has_value());
  EXPECT_EQ(c.time.settle->window, 0.5);
  EXPECT_EQ(c.time.settle->max, 4.0);
  EXPECT_EQ(c.time.settle->precision, 0.1);  // the default
  ASSERT_TRUE(c.analysis.has_value());
  EXPECT_EQ(c.analysis->accel_slope, 0.07);
  EXPECT_EQ(c.time.t_last(), 4.0);
  const cw::Schedule s = cw::schedule(c);
  EXPECT_EQ(s.n_steps, 2000000u);
  EXPECT_EQ(s.window_steps, 500000u);
  EXPECT_EQ(s.max_steps, 4000000u);
  EXPECT_EQ(s.last_step, 4000000u);
  EXPECT_EQ(s.snapshot_steps.back(), 3500000u) << "a snapshot may lie past t_end, up to max";
  // without settle: no window, the run ends at t_end
  const cw::Schedule plain = cw::schedule(cw::parse_config(base, "run.yaml"));
  EXPECT_EQ(plain.window_steps, 0u);
  EXPECT_EQ(plain.last_step, plain.n_steps);
}

TEST(ConfigSettle, BadRulesNameTheKeyAndWhatIsValid) {
  const std::string t = base + "time: {dt: 1.0e-6, t_end: 2.0, settle: ";
  EXPECT_MENTIONS(
      error_of(t + "{window: 0.5, max: 1.0}}\n"),
      "time.settle.max = 1 is out of range; valid: time.settle.max >= time.t_end = 2 s");
  EXPECT_MENTIONS(error_of(t + "{window: 0.5, max: 3.2}}\n"),
                  "time.settle.max = 3.2 is not time.t_end plus a whole number of windows; valid: "
                  "2 + k * 0.5 s");
  const std::string half_sample = error_of(t + "{window: 0.0005, max: 3.0}}\n");
  EXPECT_MENTIONS(half_sample, "time.settle.window = ");
  EXPECT_MENTIONS(half_sample,
                  "is not a whole number of samples; valid with time.settle: a "
                  "multiple of output.sample_every = 0.001");
  EXPECT_MENTIONS(error_of(t + "{window: 0.02, max: 3.0}}\n"),
                  "time.settle.window = 0.02 holds 21 samples; valid: at least 32");
  EXPECT_MENTIONS(error_of(t + "{window: 0.5}}\n"), "time.settle.max");
  EXPECT_MENTIONS(error_of(t + "{window: 0.5, max: 3.0, precision: 0}}\n"),
                  "time.settle.precision = 0 is out of range");
  EXPECT_MENTIONS(error_of(t + "{window: 0.5, max: 3.0, accel_tolerance: 0.05}}\n"),
                  "time.settle.accel_tolerance");
  EXPECT_MENTIONS(error_of(t + "{windw: 0.5, max: 3.0}}\n"), "time.settle.windw");
  EXPECT_MENTIONS(error_of(base + "analysis: {accel_slope: 0.07}\n"),
                  "analysis: the thresholds of a run config are read only by time.settle");
  EXPECT_MENTIONS(error_of(t + "{window: 0.5, max: 3.0}}\nanalysis: {windowz: 3}\n"),
                  "analysis.windowz");
  EXPECT_MENTIONS(error_of(base + "output: {snapshots: [0.0, 1.5]}\n"),
                  "0 <= output.snapshots[1] <= time.t_end = 1");
}
