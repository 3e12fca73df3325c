// The deck CSV reader of mpc-replay and bench mpc (replay_landing.hpp): a recording it
// cannot interpolate is refused with file:line, the column and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "../replay_landing.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

/// A deck CSV of `rows` rows at 0.1 s; `edit(i, line)` may change row i's text.
std::string write_deck(const std::string& name, int rows,
                       const std::function<std::string(int, const std::string&)>& edit) {
  const fs::path dir = fs::path(testing::TempDir()) / "deckland_deck_csv_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream out(path);
  out << "t,x,y,z,roll,pitch,yaw,vx,vy,vz,roll_rate,pitch_rate,yaw_rate\n";
  for (int i = 0; i < rows; ++i) {
    const std::string line = std::to_string(0.1 * i) + ",0,0,1,0.01,0.02," +
                             std::to_string(3.0 + 0.001 * i) + ",0,0,0,0,0,0";
    out << edit(i, line) << "\n";
  }
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_deck_csv(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DeckCsv, ReadsTheRecordedDeck) {
  const DeckRecording d =
      load_deck_csv((fs::path(DECKLAND_SOURCE_DIR) / "data/vrx_wamv_deck_states.csv").string());
  EXPECT_EQ(d.rows(), 893);
  const auto same = [](int, const std::string& l) { return l; };
  EXPECT_EQ(load_deck_csv(write_deck("ok.csv", 40, same)).rows(), 40);
}

TEST(DeckCsv, RefusesANonUniformTimeStep) {
  const std::string p = write_deck("step.csv", 40, [](int i, const std::string& l) {
    return i == 10 ? "1.05" + l.substr(l.find(',')) : l;
  });
  const std::string msg = error_of(p);
  EXPECT_NE(msg.find(p + ":12: t: expected rows every 0.1 s"), std::string::npos) << msg;
}

TEST(DeckCsv, RefusesATrailingComma) {
  const std::string p =
      write_deck("comma.csv", 40, [](int, const std::string& l) { return l + ","; });
  const std::string msg = error_of(p);
  EXPECT_NE(msg.find(p + ":2: expected 13 columns, got an empty last column"), std::string::npos)
      << msg;
}

TEST(DeckCsv, RefusesAnAngleJumpLargerThanPi) {
  // Row 20's yaw wrapped from about +3.02 to -3.26 rad: the interpolation would turn the
  // deck through a full circle in 0.1 s.
  const std::string p = write_deck("wrap.csv", 40, [](int i, const std::string& l) {
    if (i != 20) return l;
    std::string s = l;
    const std::size_t a = s.find(",0.01,0.02,") + 11;
    const std::size_t b = s.find(',', a);
    return s.replace(a, b - a, "-3.26");
  });
  const std::string msg = error_of(p);
  EXPECT_NE(msg.find(p + ":22: yaw: expected a continuous (unwrapped) angle"), std::string::npos)
      << msg;
}

}  // namespace
}  // namespace deckland::app
