// The `analysis:` section of a study config: defaults, parsing and the errors for bad keys.
#include <gtest/gtest.h>

#include "analysis/analysis_config.hpp"
#include "common/errors.hpp"

namespace chutewave::analysis {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_analysis_config(yaml, "study.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

TEST(AnalysisConfig, NoSectionGivesTheDocumentedDefaults) {
  const AnalysisConfig c = parse_analysis_config("study: quick\ngrid: {phi: [0.3]}\n", "s.yaml");
  EXPECT_EQ(c.skip, 0.0);
  EXPECT_EQ(c.window, WindowFunction::hann);
  EXPECT_EQ(c.pad_factor, 8);
  EXPECT_EQ(c.min_n_eff, 50.0);
  EXPECT_EQ(c.block, 1.0);
  EXPECT_EQ(c.min_blocks, 5);
  EXPECT_EQ(c.accel_slope, 0.05);
  EXPECT_EQ(c.jammed_speed, 0.1);
  EXPECT_EQ(c.min_prominence, 50.0);
  EXPECT_EQ(c.oscillation_amplitude, 0.25);
  EXPECT_EQ(c.decay_ratio, 0.5);
}

TEST(AnalysisConfig, ReadsEveryKeyAndIgnoresOtherSections) {
  const AnalysisConfig c = parse_analysis_config(R"(
study: paper
run: {time: {t_end: 400}}
figures: {fig4: {times: [0, 20]}}
analysis:
  skip: 20
  window: blackman
  pad_factor: 4
  min_n_eff: 30
  block: 2.5
  min_blocks: 8
  accel_slope: 0.02
  jammed_speed: 0.05
  min_prominence: 30
  oscillation_amplitude: 0.5
  decay_ratio: 0.3
)",
                                                 "paper.yaml");
  EXPECT_EQ(c.skip, 20.0);
  EXPECT_EQ(c.window, WindowFunction::blackman);
  EXPECT_EQ(c.pad_factor, 4);
  EXPECT_EQ(c.min_n_eff, 30.0);
  EXPECT_EQ(c.block, 2.5);
  EXPECT_EQ(c.min_blocks, 8);
  EXPECT_EQ(c.accel_slope, 0.02);
  EXPECT_EQ(c.jammed_speed, 0.05);
  EXPECT_EQ(c.min_prominence, 30.0);
  EXPECT_EQ(c.oscillation_amplitude, 0.5);
  EXPECT_EQ(c.decay_ratio, 0.3);
}

TEST(AnalysisConfig, UnknownKeyInsideAnalysisIsAnError) {
  const std::string msg = error_of("analysis:\n  skipp: 3\n");
  EXPECT_NE(msg.find("study.yaml: analysis.skipp: unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min_n_eff"), std::string::npos) << "valid keys not listed: " << msg;
  // the keys of the rule before issue 35 are gone, and say so
  EXPECT_NE(error_of("analysis: {skip_fraction: 0.1}").find("analysis.skip_fraction: unknown key"),
            std::string::npos);
}

TEST(AnalysisConfig, WrongTypesAreErrors) {
  EXPECT_NE(error_of("analysis: {skip: soon}").find("analysis.skip: must be a number"),
            std::string::npos);
  EXPECT_NE(error_of("analysis: {min_blocks: 2.5}").find("analysis.min_blocks: must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of("analysis: {window: kaiser}").find("valid: hann, blackman, rectangular"),
            std::string::npos);
  EXPECT_NE(error_of("analysis: [1, 2]").find("must be a mapping"), std::string::npos);
  EXPECT_NE(error_of("analysis: {accel_slope: [1]}").find("must be a number"), std::string::npos);
}

TEST(AnalysisConfig, OutOfRangeValuesNameTheValidRange) {
  EXPECT_NE(error_of("analysis: {decay_ratio: 1.5}").find("0 < decay_ratio < 1"),
            std::string::npos);
  EXPECT_NE(error_of("analysis: {skip: -1}").find("skip >= 0"), std::string::npos);
  EXPECT_NE(error_of("analysis: {min_blocks: 2}").find("integer 3..10000"), std::string::npos);
  EXPECT_NE(error_of("analysis: {block: 0}").find("analysis.block: value 0"), std::string::npos);
  EXPECT_NE(error_of("analysis: {min_n_eff: 1}").find("min_n_eff >= 2"), std::string::npos);
  EXPECT_NE(error_of("analysis: {min_prominence: 0.5}").find("min_prominence >= 1"),
            std::string::npos);
  EXPECT_NE(error_of("analysis: {jammed_speed: .nan}").find("finite"), std::string::npos);
}

TEST(AnalysisConfig, MalformedYamlAndMissingFileAreErrors) {
  EXPECT_NE(error_of("analysis: {skip: [1, 2}").find("malformed YAML"), std::string::npos);
  try {
    load_analysis_config("/nonexistent/study.yaml");
    ADD_FAILURE() << "missing config accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/study.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace chutewave::analysis
