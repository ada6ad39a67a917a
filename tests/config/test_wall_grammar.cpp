// The wall grammar (config/wall_grammar.hpp): the ranges the table states are the ones parsing
// enforces, its defaults are the structs', and a wall alone resolves to known parameters,
// label and class.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "config/load.hpp"
#include "config_errors.hpp"

namespace cw = chutewave;
using chutewave::testing::error_of;

namespace {

const std::string base = "particles: {phi: 0.35}\n";

// A hi wall that takes `key` (a random layer for its own keys, hex for the others).
std::string wall_with(const std::string& key, const std::string& value) {
  const bool random = key == "polydispersity" || key == "target_coverage" || key == "seed";
  return base + "walls: {hi: {geometry: bumpy, lattice: " + (random ? "random" : "hex") +
         (key == "friction" ? "" : ", friction: 0") + ", " + key + ": " + value + "}}\n";
}

}  // namespace

TEST(WallGrammar, DefaultsAreTheStructsDefaults) {
  const cw::WallSpec w;
  EXPECT_EQ(cw::wall_key("lattice").default_word, cw::to_string(w.lattice));
  EXPECT_EQ(cw::wall_key("rows").default_word, cw::to_string(w.rows));
  EXPECT_EQ(cw::wall_key("fit").default_word, cw::to_string(w.fit));
  EXPECT_EQ(*cw::wall_key("target_coverage").default_number, w.target_coverage);
  EXPECT_EQ(cw::BumpySpec{}.target_coverage, 0.82);
  EXPECT_EQ(w.target_coverage, 0.82);
}

TEST(WallGrammar, ParsingEnforcesEachRangeOfTheTable) {
  // Closed bounds accepted, a value beyond each bound refused with the key and the range.
  EXPECT_EQ(error_of(wall_with("friction", "0")), "");
  EXPECT_MENTIONS(error_of(wall_with("friction", "-0.01")),
                  "walls.hi.friction = -0.01 is out of range; valid: walls.hi.friction >= 0");
  EXPECT_MENTIONS(error_of(wall_with("diameter", "0")),
                  "walls.hi.diameter = 0 is out of range; valid: walls.hi.diameter > 0 m");
  EXPECT_EQ(error_of(wall_with("polydispersity", "0.99")), "");
  EXPECT_MENTIONS(error_of(wall_with("polydispersity", "1")),
                  "valid: 0 <= walls.hi.polydispersity < 1");
  EXPECT_EQ(error_of(wall_with("target_coverage", "0.85")), "");
  EXPECT_MENTIONS(error_of(wall_with("target_coverage", "0.851")),
                  "valid: 0 < walls.hi.target_coverage <= 0.85");
  EXPECT_MENTIONS(error_of(wall_with("target_coverage", "0")), "walls.hi.target_coverage = 0");
  EXPECT_MENTIONS(error_of(wall_with("seed", "-1")), "walls.hi.seed");
  EXPECT_MENTIONS(error_of(wall_with("rows", "z")), "walls.hi.rows: unknown rows 'z'; valid: x, y");
  EXPECT_MENTIONS(error_of(wall_with("fit", "tight")),
                  "unknown fit 'tight'; valid: stretch, compress, nearest");
  // A key on a lattice that does not take it names the lattices that do.
  EXPECT_MENTIONS(
      error_of(base + "walls: {hi: {geometry: bumpy, friction: 0, lattice: square, "
                      "rows: y}}\n"),
      "walls.hi.rows: does not apply to a square lattice; valid: rows with lattice: hex");
  EXPECT_MENTIONS(error_of(base + "walls: {hi: {geometry: bumpy, friction: 0, lattice: random, "
                                  "spacing: 0.002}}\n"),
                  "valid: spacing with lattice: hex or square");
}

TEST(WallGrammar, ParticlePolydispersityIsValidBelowOne) {
  // The drift of issue 30: the schema allowed 0.5, the engine anything below 1. Below 1 every
  // diameter d(1-p) is positive; 0.9 is a valid run config.
  EXPECT_EQ(error_of("particles: {phi: 0.2, polydispersity: 0.9}\n"), "");
  EXPECT_MENTIONS(error_of("particles: {phi: 0.2, polydispersity: 1}\n"),
                  "particles.polydispersity = 1 is out of range; valid: 0 <= "
                  "particles.polydispersity < 1");
}

TEST(WallGrammar, AWallAloneResolvesToItsParametersLabelAndClass) {
  cw::Config c;
  c.walls.lo = cw::parse_wall("flat-rough", "wall", "wall");
  auto j = nlohmann::json::parse(cw::wall_json(c, 0));
  EXPECT_EQ(j["name"], "flat-rough");
  EXPECT_EQ(j["params"], nlohmann::json::parse(R"({"geometry": "flat", "friction": 0.5})"));
  EXPECT_EQ(j["label"], "flat-rough");
  EXPECT_EQ(j["class"], "FR");

  c.walls.lo = cw::parse_wall("bumpy-smooth", "wall", "wall");
  j = nlohmann::json::parse(cw::wall_json(c, 0));
  EXPECT_EQ(j["params"]["spacing"], 0.002);
  EXPECT_EQ(j["params"]["lattice"], "hex");
  EXPECT_EQ(j["params"]["rows"], "x");
  EXPECT_EQ(j["class"], "BS");

  c.walls.lo = cw::parse_wall(R"({"geometry": "bumpy", "friction": 0.3, "lattice": "random"})",
                              "wall", "wall");
  cw::validate_wall(c, 0, "wall");
  j = nlohmann::json::parse(cw::wall_json(c, 0));
  EXPECT_EQ(j["name"], nullptr);
  EXPECT_EQ(j["params"]["polydispersity"], 0.1);  // particles.polydispersity
  EXPECT_EQ(j["params"]["target_coverage"], 0.82);
  EXPECT_EQ(j["params"]["seed"], 1);  // the run's
  EXPECT_FALSE(j["params"].contains("spacing"));
  EXPECT_EQ(j["label"], "bumpy random d_w=0.002 p=0.1 target_coverage=0.82 mu=0.3");
  EXPECT_EQ(j["class"], "BR");
}

TEST(WallGrammar, ABadWallAloneNamesTheKeyAndWhatIsValid) {
  try {
    cw::parse_wall("{geometry: bumpy, friction: 0, lattice: fcc}", "wall", "wall");
    FAIL() << "lattice fcc parsed";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()),
                    "wall.lattice: unknown lattice 'fcc'; valid: hex, "
                    "square, random");
  }
  cw::Config c;
  c.walls.lo = cw::parse_wall("{geometry: flat, friction: -1}", "wall", "wall");
  try {
    cw::validate_wall(c, 0, "wall");
    FAIL() << "friction -1 accepted";
  } catch (const cw::InputError& e) {
    EXPECT_MENTIONS(std::string(e.what()), "wall.friction = -1 is out of range");
  }
}
