// Particles files (docs/design.md §2 CSV) and initial_state() reading them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "observables/observables.hpp"
#include "output/output.hpp"
#include "setup/packing.hpp"

namespace cw = chutewave;

namespace {

class CsvFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("chutewave_csv_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& text) {
    const auto path = (dir_ / "particles.csv").string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // The InputError message of reading `text` ("" if it reads).
  std::string error_of(const std::string& text) {
    const std::string path = write(text);
    try {
      cw::read_particles_csv(path, 2500.0);
    } catch (const cw::InputError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

#define EXPECT_MENTIONS(msg, part)               \
  EXPECT_NE((msg).find(part), std::string::npos) \
      << "message should name '" << (part) << "': " << (msg)

const std::string header = "x,y,z,vx,vy,vz,wx,wy,wz,radius\n";

}  // namespace

TEST_F(CsvFile, ReadsEveryColumnAndFillsMassAndInertia) {
  const std::string path = write(header +
                                 "# two spheres about to collide head-on\n"
                                 "0.01,0.02,0.025,1.5,0,0,0,0,10,0.001\r\n"
                                 "\n"
                                 " 0.0125 , 0.02, 0.025, -1.5, 0, 0, 0, 0, 0, 1.1e-3\n");
  const cw::Particles p = cw::read_particles_csv(path, 2500.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.x[0], 0.01);
  EXPECT_EQ(p.y[0], 0.02);
  EXPECT_EQ(p.z[1], 0.025);
  EXPECT_EQ(p.vx[0], 1.5);
  EXPECT_EQ(p.vx[1], -1.5);
  EXPECT_EQ(p.wz[0], 10.0);
  EXPECT_EQ(p.radius[1], 1.1e-3);
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(1.1e-3, 3);
  EXPECT_NEAR(p.mass[1], m, 1e-15 * m);
  EXPECT_NEAR(p.inertia[1], 0.4 * m * 1.1e-3 * 1.1e-3, 1e-15 * m * 1e-6);
  ASSERT_EQ(p.fx.size(), 2u);
  EXPECT_EQ(p.fx[1], 0.0);
}

TEST_F(CsvFile, ErrorsNameFileLineAndColumn) {
  std::string msg = error_of("x,y,z,vx,vy,vz,wx,wy,radius\n");
  EXPECT_MENTIONS(msg, "particles.csv:1: the header is");
  EXPECT_MENTIONS(msg, "valid: x,y,z,vx,vy,vz,wx,wy,wz,radius");

  msg = error_of(header + "0,0,0.01,0,0,0,0,0,0,0.001\n0,0,0.01,abc,0,0,0,0,0,0.001\n");
  EXPECT_MENTIONS(msg, "particles.csv:3:10: column vx: expected a finite number, got 'abc'");

  EXPECT_MENTIONS(error_of(header + "0,0,0.01,0,0,0,0,0,0\n"),
                  "particles.csv:2: 9 values; valid: 10");
  EXPECT_MENTIONS(error_of(header + "0,0,0.01,0,0,0,0,0,0,0.001,7\n"), "more than 10 values");
  EXPECT_MENTIONS(error_of(header + "0,0,0.01,0,0,0,0,0,0,-0.001\n"),
                  "column radius: -0.001 is out of range");
  EXPECT_MENTIONS(error_of(header + "0,0,0.01,0,0,0,0,0,0,0\n"), "radius");
  EXPECT_MENTIONS(error_of(header + "0,0,nan,0,0,0,0,0,0,0.001\n"), "column z");
  EXPECT_MENTIONS(error_of(header + "0,,0.01,0,0,0,0,0,0,0.001\n"), "column y");
  EXPECT_MENTIONS(error_of(""), "particles.csv: empty");
  EXPECT_MENTIONS(error_of(header), "no particles after the header");
  try {
    cw::read_particles_csv((dir_ / "absent.csv").string(), 2500.0);
    FAIL() << "a missing file must be an InputError";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), "absent.csv: cannot open the particles file");
  }
}

TEST_F(CsvFile, InitialStateWrapsThePeriodicDirectionsAndMeasuresPhi) {
  const std::string path = write(header +
                                 "-0.001,0.051,0.01,0,0,0,0,0,0,0.001\n"
                                 "0.02,0.02,0.03,0,0,0,0,0,0,0.002\n");
  cw::Config c;
  c.particles.initial_file = path;
  cw::validate(c);
  const cw::Packing pk = cw::initial_state(c);
  ASSERT_EQ(pk.particles.size(), 2u);
  EXPECT_NEAR(pk.particles.x[0], 0.049, 1e-15);
  EXPECT_NEAR(pk.particles.y[0], 0.001, 1e-15);
  const double solid = 4.0 / 3.0 * std::numbers::pi * (std::pow(0.001, 3) + std::pow(0.002, 3));
  EXPECT_NEAR(pk.phi_actual, solid / std::pow(0.05, 3), 1e-15);
}

TEST_F(CsvFile, InitialStateFromConfigFileReportsAnUnreadableParticlesFile) {
  const auto cfg = dir_ / "run.yaml";
  std::ofstream(cfg) << "particles: {initial: {file: nothere.csv}}\n";
  const cw::Config c = cw::load_config(cfg.string());
  try {
    cw::initial_state(c);
    FAIL() << "a missing particles file must be an InputError";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), (dir_ / "nothere.csv").string());
  }
}

TEST_F(CsvFile, InitialStateFromARunFileTakesItsLastSnapshot) {
  cw::Config c;
  c.particles.phi = 0.3;
  c.box = {0.012, 0.012, 0.012};
  const cw::Packing pk = cw::make_packing(c);
  cw::Particles later = pk.particles;
  for (std::size_t i = 0; i < later.size(); ++i) later.vy[i] -= 0.5;  // as if it had fallen
  cw::RunRecord rec;
  rec.snapshots = {cw::take_snapshot(0.0, pk.particles), cw::take_snapshot(0.05, later)};
  cw::RunInfo info;
  info.config_yaml = cw::resolved_yaml(c);
  info.n_particles = static_cast<std::int64_t>(later.size());
  info.box = {c.box.lx, c.box.ly, c.box.lz};
  const std::string run = (dir_ / "run.h5").string();
  cw::write_run_file(run, info, rec);

  cw::Config from_file = c;
  from_file.particles.phi.reset();
  from_file.particles.initial_file = run;
  from_file.particles.density = 1000.0;
  cw::validate(from_file);
  const cw::Packing back = cw::initial_state(from_file);
  ASSERT_EQ(back.particles.size(), later.size());
  for (std::size_t i = 0; i < later.size(); ++i) {
    ASSERT_EQ(back.particles.x[i], later.x[i]) << "particle " << i;
    ASSERT_EQ(back.particles.vy[i], later.vy[i]) << "particle " << i;
    ASSERT_EQ(back.particles.radius[i], later.radius[i]) << "particle " << i;
    ASSERT_NEAR(back.particles.mass[i], later.mass[i] * 1000.0 / 2500.0, 1e-12 * later.mass[i]);
  }
  EXPECT_NEAR(back.phi_actual, pk.phi_actual, 1e-12);

  from_file.particles.initial_file = (dir_ / "absent.h5").string();
  try {
    cw::initial_state(from_file);
    FAIL() << "a missing run file must be an InputError";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), "absent.h5");
  }
}
