// A run whose initial state came from a file (issue 21): chute-analyze classify carries the
// run.h5 record initial_state into metrics.json, and phi_target is particles.initial.phi.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "analysis/cli.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

void add_string_attribute(const std::string& path, const char* name, const std::string& value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* s = value.c_str();
  H5Awrite(a, type, &s);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}

int cli(const std::vector<std::string>& args, std::string* err = nullptr) {
  std::ostringstream out, e;
  const int code = run_cli(args, out, e);
  if (err) *err = e.str();
  return code;
}

testing::SyntheticRun wave() {
  return testing::make_run(
      2001, 0.002, 0.0,
      [](double t) { return 0.025 + 1.0e-3 * std::sin(2.0 * std::numbers::pi * 17.0 * t); },
      [](double) { return -9.0; });
}

}  // namespace

TEST(InitialStateMetrics, ClassifyCarriesTheRecordAndTheThinningTarget) {
  testing::TempDir dir;
  const std::string run = dir.file("run.h5"), spec = dir.file("s.h5"), m = dir.file("m.json");
  testing::SyntheticRun r = wave();
  r.config_yaml =
      "seed: 1\nparticles:\n  diameter: 0.002\n  initial:\n    file: \"a/run.h5\"\n"
      "    replicate: [1, 1]\n    phi: 0.5\n    perturb: 0.0\n";
  testing::write_run(run, r);
  const std::string record =
      R"({"file": "a/run.h5", "kind": "run", "sha256": "ab", "t": 4.0, "operations": )"
      R"([{"op": "thin", "phi_target": 0.5, "n": 900, "phi": 0.5001}], "source": null})";
  add_string_attribute(run, "initial_state", record);
  std::string err;
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}, &err), 0) << err;
  ASSERT_EQ(cli({"classify", run, spec, "--out", m}, &err), 0) << err;
  std::ifstream in(m);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["initial_state"], nlohmann::json::parse(record));
  EXPECT_EQ(j["initial_state"]["t"], 4.0);
  EXPECT_EQ(j["phi_target"], 0.5) << "particles.initial.phi is the run's target";
}

TEST(InitialStateMetrics, RandomPackingHasNoRecordAndABrokenRecordExitsTwo) {
  testing::TempDir dir;
  const std::string run = dir.file("run.h5"), spec = dir.file("s.h5"), m = dir.file("m.json");
  testing::write_run(run, wave());
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}), 0);
  ASSERT_EQ(cli({"classify", run, spec, "--out", m}), 0);
  std::ifstream in(m);
  EXPECT_TRUE(nlohmann::json::parse(in)["initial_state"].is_null());

  add_string_attribute(run, "initial_state", "{not json");
  std::string err;
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}, &err), 0) << err;  // of the changed file
  EXPECT_EQ(cli({"classify", run, spec, "--out", m}, &err), 2);
  EXPECT_NE(err.find("initial_state"), std::string::npos) << err;
}

}  // namespace chutewave::analysis
