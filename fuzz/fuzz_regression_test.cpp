// Every input of fuzz/regressions/<target>/ (inputs that once crashed a fuzz target, or made
// it throw an unexpected exception) through the target's entry point (fuzz_entries.hpp): each
// must now be rejected with a clean error (app::ConfigError, std::invalid_argument or a plain
// std::runtime_error, with a message), and nothing else may escape. For ros_messages
// (Target::regressions_rejected false) each must run through without an exception, and a
// rejection must name the refused message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_entries.hpp"

namespace deckland::fuzz {

/// gtest's name of a parameter (found by argument-dependent lookup).
void PrintTo(const Target& target, std::ostream* os) {
  *os << target.name;
}

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> regression_inputs(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(DECKLAND_SOURCE_DIR) / "fuzz" / "regressions" / target;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzRegression : public testing::TestWithParam<Target> {};

TEST_P(FuzzRegression, EveryInputIsRejectedWithAMessage) {
  const Target& target = GetParam();
  for (const fs::path& file : regression_inputs(target.name)) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string input = text.str();
    Outcome o;
    EXPECT_NO_THROW(o = target.run(input));
    if (target.regressions_rejected) {
      EXPECT_FALSE(o.accepted);
    }
    if (!o.accepted) {
      EXPECT_FALSE(o.error.empty());
    }
  }
}

std::string target_name(const testing::TestParamInfo<Target>& param) {
  return param.param.name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression,
                         testing::ValuesIn(targets().begin(), targets().end()), target_name);

}  // namespace
}  // namespace deckland::fuzz
