#pragma once
// The checkout's scenario files, and copies of them with one piece of text replaced (for the
// bad-input tests). Header-only; S4C_MODELS_DIR is compiled into every test.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace s4c::testing {

inline std::string ScenarioFile(const std::string& name) {
  return (std::filesystem::path(S4C_MODELS_DIR).parent_path() / "scenarios" / name).string();
}

/// scenarios/<name> with the first `from` replaced by `to`, written to a temporary file (one per
/// scenario name and process; a later call overwrites it). Returns its path.
inline std::string MutatedScenario(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(ScenarioFile(name));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << name << ": no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto p = std::filesystem::temp_directory_path() /
                 ("s4c_" + std::filesystem::path(name).stem().string() + "_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace s4c::testing
