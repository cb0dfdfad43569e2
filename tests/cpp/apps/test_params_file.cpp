// softgrip-rig --params: the identification result (the JSON `softgrip identify --out`
// writes) becomes the controllers' model, its standard errors the adaptation scaling; every
// bad file is refused with a message naming the file, the key and, where it has one, the
// line and column.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "params_file.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/adaptive_sliding_controller.hpp"

using namespace softgrip;
using namespace softgrip::apps;

namespace {
// The layout of IdentificationResult.to_dict() (python/softgrip/identification.py): the
// finger's keys, std_errors for K, D, alpha, and a summary that the rig does not read.
const char* kIdentified = R"({
  "lengths": [0.06, 0.08],
  "masses": [0.015, 0.022],
  "stiffness": [0.05, 0.09],
  "damping": [0.004, 0.0025],
  "alpha": [0.07, 0.055],
  "gravity": [0.0, 9.81],
  "std_errors": {
    "stiffness": [0.004, 1e-05],
    "damping": [0.0003, NaN],
    "alpha": [0.0001, 0.0001]
  },
  "identification": {"method": "output-error", "log": "ramp.csv", "samples": 20000,
                     "residual_rms": [0.002, 0.002], "warnings": [], "excitation": null,
                     "units": {"lengths": "m"}}
})";

std::string write(const std::string& text, const std::string& name = "identified.json") {
  // one file per test: ctest -j runs the tests of this executable as parallel processes
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = ::testing::TempDir() + test + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// The error message of loading `text` with one regex replacement ("" if it loads).
std::string errorWith(const std::string& pattern, const std::string& replacement) {
  const std::string text = kIdentified;
  const std::string changed = std::regex_replace(text, std::regex(pattern), replacement,
                                                 std::regex_constants::format_first_only);
  EXPECT_NE(changed, text) << pattern;
  try {
    loadIdentifiedParams(write(changed, "bad_params.json"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

RigConfig exampleConfig() { return loadRigConfig(std::string(SOFTGRIP_EXAMPLES_DIR) + "/rig.toml"); }
}  // namespace

TEST(ParamsFile, IdentifiedFileGivesTheModelAndTheStandardErrors) {
  const IdentifiedParams p = loadIdentifiedParams(write(kIdentified));
  EXPECT_EQ(p.model.length, Vec2(0.06, 0.08));
  EXPECT_EQ(p.model.mass, Vec2(0.015, 0.022));
  EXPECT_EQ(p.model.stiffness, Vec2(0.05, 0.09));
  EXPECT_EQ(p.model.damping, Vec2(0.004, 0.0025));
  EXPECT_EQ(p.model.alpha, Vec2(0.07, 0.055));
  ASSERT_EQ(p.theta_std.size(), 6);
  EXPECT_TRUE(std::isnan(p.theta_std[0]) && std::isnan(p.theta_std[1]));  // masses: measured
  EXPECT_EQ(p.theta_std[2], 0.004);
  EXPECT_EQ(p.theta_std[3], 1e-05);
  EXPECT_EQ(p.theta_std[4], 0.0003);
  EXPECT_TRUE(std::isnan(p.theta_std[5]));  // NaN as Python's json writes it: unknown
}

// The adaptive controller starts at the file's parameters, with Ld_j = gamma u_j^2 and
// u_j = max(3 sigma_j, 0.1 theta_j) or, without a standard error, u_j = 0.3 theta_j (the
// numbers below are the file's, worked out by hand).
TEST(ParamsFile, ControllersStartFromTheIdentificationResult) {
  const IdentifiedParams p = loadIdentifiedParams(write(kIdentified));
  const RigConfig cfg = exampleConfig();
  auto ctrl = makeController(cfg, "adaptive", &p);
  const auto* a = dynamic_cast<const AdaptiveSlidingController2*>(ctrl.get());
  ASSERT_NE(a, nullptr);
  const double th[6] = {0.015, 0.022, 0.05, 0.09, 0.004, 0.0025};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(a->thetaHat()[j], th[j]) << j;
  const AdaptationScaling s;
  const double u[4] = {0.3 * 0.015, 0.3 * 0.022, 3 * 0.004, 0.1 * 0.09};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(a->Ld()[j], s.gamma * u[j] * u[j], 1e-12 * a->Ld()[j]) << j;
  // without the file: the thesis finger x estimate_scale
  auto plain = makeController(cfg, "adaptive");
  const auto* b = dynamic_cast<const AdaptiveSlidingController2*>(plain.get());
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->thetaHat()[2], 0.068);
}

TEST(ParamsFile, ThesisPresetInTheConfigKeepsTable41WithTheFilesModel) {
  const IdentifiedParams p = loadIdentifiedParams(write(kIdentified));
  RigConfig cfg = exampleConfig();
  cfg.controller.adaptive_preset = "thesis";
  auto ctrl = makeController(cfg, "adaptive", &p);
  const auto* a = dynamic_cast<const AdaptiveSlidingController2*>(ctrl.get());
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->Ld(), ThetaVec<2>::Constant(6, 0.001));
  EXPECT_EQ(a->thetaHat()[3], 0.09);
}

TEST(ParamsFile, MissingKeysAndWrongValuesNameFileAndKey) {
  std::string e = errorWith(R"(  "damping": \[0.004, 0.0025\],\n)", "");
  EXPECT_NE(e.find("bad_params.json: damping: missing (required)"), std::string::npos) << e;
  e = errorWith(R"("stiffness": \[0.05, 0.09\])", R"("stiffness": "stiff")");
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(bad_params\.json:4:16: stiffness: expected an array of 2 numbers, got a string)"))) << e;
  e = errorWith(R"("alpha": \[0.07, 0.055\])", R"("alpha": [0.07, 0.05, 0.04])");
  EXPECT_NE(e.find("alpha: expected 2 numbers"), std::string::npos) << e;
  e = errorWith(R"("masses": \[0.015,)", R"("masses": [-0.015,)");
  EXPECT_NE(e.find("bad_params.json: "), std::string::npos) << e;
  EXPECT_NE(e.find("mass"), std::string::npos) << e;
  e = errorWith(R"("lengths": \[0.06, 0.08\])", R"("lengths": [0.06, NaN])");
  EXPECT_NE(e.find("lengths[1]: must be finite"), std::string::npos) << e;
  e = errorWith(R"("gravity")", R"("gravty")");
  EXPECT_NE(e.find("gravty: unknown key"), std::string::npos) << e;
  e = errorWith(R"("damping": \[0.0003, NaN\])", R"("damping": [-0.0003, NaN])");
  EXPECT_NE(e.find("std_errors.damping[0]: must be >= 0"), std::string::npos) << e;
  e = errorWith(R"("alpha": \[0.0001, 0.0001\])", R"("K": [0.0001, 0.0001])");
  EXPECT_NE(e.find("std_errors.K: unknown key"), std::string::npos) << e;
}

TEST(ParamsFile, BrokenJsonAndMissingFilesAreRefusedWithPosition) {
  std::string e = errorWith(R"("masses": \[0.015, 0.022\],)", R"("masses": [0.015 0.022],)");
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(bad_params\.json:3:\d+: expected '\]' \(not valid JSON\))"))) << e;
  e = errorWith(R"("masses")", R"("lengths")");
  EXPECT_NE(e.find("duplicate key \"lengths\""), std::string::npos) << e;
  try {
    loadIdentifiedParams(::testing::TempDir() + "does_not_exist.json");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("does_not_exist.json: cannot read"), std::string::npos);
  }
  try {
    loadIdentifiedParams(write("[1, 2]", "array.json"));
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("array.json:1:1: (top level): expected an object"), std::string::npos)
        << err.what();
  }
}
