// Walls given as parameters (issue 17): parsing, defaults, validation with the key named, the
// resolved config's round trip, and the derived numbers chute validate prints.
#include <gtest/gtest.h>

#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "config_errors.hpp"
#include "setup/packing.hpp"
#include "walls/walls.hpp"

namespace cw = chutewave;

namespace {

using chutewave::testing::error_of;

const std::string base = "particles: {phi: 0.35}\n";

}  // namespace

TEST(WallConfig, MappingWallsParseWithDefaultsFromTheBumpyBlock) {
  const cw::Config c =
      cw::parse_config(base +
                           "bumpy: {diameter: 0.0025, spacing: 0.003}\n"
                           "walls:\n  lo: {geometry: flat, friction: 0.3}\n"
                           "  hi: {geometry: bumpy, friction: 0.5, lattice: square}\n",
                       "run.yaml");
  EXPECT_EQ(c.walls.lo, cw::WallKind::custom);
  const cw::WallParams lo = cw::wall_params(c, 0), hi = cw::wall_params(c, 1);
  EXPECT_EQ(lo.geometry, cw::WallGeometry::flat);
  EXPECT_EQ(lo.friction, 0.3);
  EXPECT_EQ(hi.geometry, cw::WallGeometry::bumpy);
  EXPECT_EQ(hi.friction, 0.5);
  EXPECT_EQ(hi.bumpy.diameter, 0.0025);
  EXPECT_EQ(hi.bumpy.spacing, 0.003);
  EXPECT_EQ(hi.bumpy.lattice, cw::WallLattice::square);
  EXPECT_EQ(cw::wall_label(c, 0), "flat mu=0.3");
  EXPECT_EQ(cw::wall_label(c, 1), "bumpy square d_w=0.0025 a=0.003 mu=0.5");
}

TEST(WallConfig, NamedWallsMeanThePapersParameters) {
  cw::Config c =
      cw::parse_config(base + "contact: {mu: 0.4}\nbumpy: {spacing: 0.0025}\n", "run.yaml");
  const cw::WallParams fr = cw::wall_params(c, 0), bs = cw::wall_params(c, 1);
  EXPECT_EQ(fr.geometry, cw::WallGeometry::flat);
  EXPECT_EQ(fr.friction, 0.4) << "flat-rough takes the particles' mu";
  EXPECT_EQ(bs.geometry, cw::WallGeometry::bumpy);
  EXPECT_EQ(bs.friction, 0.0);
  EXPECT_EQ(bs.bumpy.spacing, 0.0025);
  EXPECT_EQ(bs.bumpy.lattice, cw::WallLattice::hex);
  EXPECT_EQ(cw::wall_label(c, 0), "flat-rough");
  EXPECT_EQ(cw::wall_label(c, 1), "bumpy-smooth");
}

TEST(WallConfig, BadWallValuesNameTheKeyAndWhatIsValid) {
  std::string msg = error_of(base +
                             "walls: {hi: {geometry: bumpy, friction: 0, diameter: 0.003, "
                             "spacing: 0.0025}}\n");
  EXPECT_MENTIONS(msg, "walls.hi.spacing = 0.0025 is out of range");
  EXPECT_MENTIONS(msg, "walls.hi.spacing >= walls.hi.diameter = 0.003");
  msg = error_of(base + "walls: {lo: {geometry: flat, friction: -0.1}}\n");
  EXPECT_MENTIONS(msg, "walls.lo.friction = -0.1 is out of range");
  EXPECT_MENTIONS(msg, "walls.lo.friction >= 0");
  msg = error_of(base + "walls: {hi: {geometry: bumpy, friction: 0, spacing: 0.03}}\n");
  EXPECT_MENTIONS(msg, "walls.hi.spacing <= box.lx/2 = 0.025");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: flat, friction: 0, spacing: 0.003}}\n"),
                  "walls.hi.spacing: belongs to bumpy walls only");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {friction: 0}}\n"),
                  "walls.hi.geometry: missing; valid: flat, bumpy");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: bumpy}}\n"),
                  "walls.hi.friction: missing");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: wavy, friction: 0}}\n"),
                  "valid: flat, bumpy");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: bumpy, friction: 0, lattice: fcc}}\n"),
                  "walls.hi.lattice: unknown lattice 'fcc'; valid: hex, square");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: bumpy, friction: 0, roughness: 1}}\n"),
                  "unknown key 'walls.hi.roughness'");
  EXPECT_MENTIONS(error_of(base + "walls: {lo: [flat, 0.5]}\n"), "walls.lo");
}

TEST(WallConfig, LatticeThatDoesNotFitThePeriodicBoxIsAnErrorNamingTheKey) {
  // Two wall spheres must fit across each periodic direction: 9 mm of flow direction hold two
  // rows of 4.5 mm, not of 5 mm.
  const std::string box = "particles: {phi: 0.1}\nbox: {lx: 0.02, ly: 0.009, lz: 0.02}\n";
  const std::string msg = error_of(box +
                                   "walls: {hi: {geometry: bumpy, friction: 0, spacing: 0.005,"
                                   " lattice: square}}\n");
  EXPECT_MENTIONS(msg, "walls.hi.spacing = 0.005 is out of range");
  EXPECT_MENTIONS(msg, "box.ly/2 = 0.0045");
  const cw::Config ok = cw::parse_config(
      box + "walls: {hi: {geometry: bumpy, friction: 0, spacing: 0.0045, lattice: square}}\n",
      "run.yaml");
  const cw::WallSet ws(ok, 0);
  EXPECT_EQ(ws.side[1].lattice.ny, 2);
  EXPECT_EQ(ws.side[1].lattice.nx, 4);
}

TEST(WallConfig, ResolvedYamlRoundTripsCustomWalls) {
  const cw::Config c = cw::parse_config(
      base +
          "walls: {lo: {geometry: flat, friction: 0}, hi: {geometry: bumpy, friction: 0.25, "
          "spacing: 0.003}}\n",
      "run.yaml");
  const std::string text = cw::resolved_yaml(c);
  EXPECT_MENTIONS(text, "lattice: hex");
  EXPECT_MENTIONS(text, "    diameter: 0.002\n");  // the bumpy block's default, filled
  const cw::Config back = cw::parse_config(text, "resolved.yaml");
  EXPECT_TRUE(cw::same_settings(c, back)) << text;
  EXPECT_EQ(cw::resolved_yaml(back), text);
  cw::Config other = back;
  other.walls.hi.friction = 0.5;
  EXPECT_FALSE(cw::same_settings(c, other)) << "a wall's friction is a setting";
}

TEST(WallConfig, DescribeWallsGivesLatticeCoverageAndHollowDepth) {
  const cw::Config c = cw::parse_config(
      "particles: {phi: 0.3}\nbox: {lx: 0.02, ly: 0.02, lz: 0.02}\n"
      "walls: {lo: flat-rough, hi: {geometry: bumpy, friction: 0, diameter: 0.002, spacing: "
      "0.002, lattice: square}}\n",
      "run.yaml");
  const std::string text = cw::describe_walls(c);
  EXPECT_MENTIONS(text, "wall lo:            flat-rough: flat, friction 0.5");
  EXPECT_MENTIONS(text, "square, 10 x 10 spheres of d_w = 0.002 m");
  EXPECT_MENTIONS(text, "coverage:         78.5 %");  // pi/4
  EXPECT_MENTIONS(text, "sinks 0.293 d");             // (2 - sqrt 2) r = 0.2929 d
  const std::string json = cw::wall_params_json(c, 1);
  EXPECT_MENTIONS(json, "\"lattice\": \"square\"");
  EXPECT_MENTIONS(json, "\"nx\": 10");
  EXPECT_MENTIONS(cw::wall_params_json(c, 0), "\"friction\": 0.5}");
}

TEST(WallConfig, PackingKeepsClearOfEachWallsOwnSpheres) {
  // Large spheres on the lo wall, small ones on the hi wall: no particle overlaps either.
  const cw::Config c = cw::parse_config(
      "particles: {phi: 0.4}\nbox: {lx: 0.012, ly: 0.012, lz: 0.012}\n"
      "walls: {lo: {geometry: bumpy, friction: 0.5, diameter: 0.003, spacing: 0.003},"
      " hi: {geometry: bumpy, friction: 0, diameter: 0.001, spacing: 0.002, lattice: square}}\n",
      "run.yaml");
  const cw::Packing pk = cw::initial_state(c);
  const cw::OverlapReport rep = cw::measure_overlaps(pk.particles, c);
  EXPECT_LE(rep.max_wall, 1e-3 * c.particles.diameter);
  EXPECT_LE(rep.max_pair, 1e-3 * c.particles.diameter);
  EXPECT_NEAR(pk.phi_actual, 0.4, 0.02);
}
