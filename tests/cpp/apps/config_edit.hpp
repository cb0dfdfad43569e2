// Shared by the rig-config tests: load an example config with one regex replacement and
// return the error it raises ("" if none).
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "rig_config.hpp"

namespace softgrip::apps::test {

inline std::string readFile(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Loads `example` with the first match of `pattern` replaced; the ConfigError's message, ""
/// if it loads. The edited copy is written to one file per test (ctest -j runs the tests of
/// one executable as parallel processes), named after the test and `suffix`.
inline std::string configErrorWith(const std::string& example, const std::string& pattern,
                                   const std::string& replacement, const std::string& suffix) {
  const std::string text = readFile(example);
  const std::string changed =
      std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(changed, text) << pattern;
  const std::string path =
      ::testing::TempDir() + ::testing::UnitTest::GetInstance()->current_test_info()->name() + suffix;
  std::ofstream(path) << changed;
  try {
    loadRigConfig(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace softgrip::apps::test
