/// Deck CSV loading and interpolation for the landing replay.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "deckland/app/yaml_config.hpp"
#include "replay_landing.hpp"

namespace deckland::app {

namespace {
constexpr const char* kHeader = "t,x,y,z,roll,pitch,yaw,vx,vy,vz,roll_rate,pitch_rate,yaw_rate";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
}  // namespace

DeckRecording load_deck_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the deck CSV", path));
  }
  std::string line;
  if (!std::getline(in, line) || trim(line) != kHeader) {
    throw ConfigError(
        fmt::format("{}:1: expected the header '{}', got '{}'", path, kHeader, trim(line)));
  }
  DeckRecording rec;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    if (trim(line).back() == ',') {  // getline yields no empty last cell: 13 numbers and a ','
      throw ConfigError(
          fmt::format("{}:{}: expected 13 columns, got an empty last column", path, line_no));
    }
    std::stringstream ss(line);
    std::string cell;
    std::array<double, 13> v{};
    std::size_t n = 0;
    while (std::getline(ss, cell, ',')) {
      if (n >= v.size()) {
        throw ConfigError(fmt::format("{}:{}: expected 13 columns, got more", path, line_no));
      }
      const std::string c = trim(cell);
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != c.size() || c.empty() || !std::isfinite(value)) {
        throw ConfigError(fmt::format("{}:{}: column {}: expected a finite number, got '{}'", path,
                                      line_no, n + 1, c));
      }
      v[n++] = value;
    }
    if (n != v.size()) {
      throw ConfigError(fmt::format("{}:{}: expected 13 columns, got {}", path, line_no, n));
    }
    math::Vector12 x;
    for (int i = 0; i < 12; ++i) x(i) = v[static_cast<std::size_t>(i) + 1];
    if (!rec.t.empty() && std::abs(v[0] - rec.t.back() - rec.dt) > 1e-6) {
      throw ConfigError(
          fmt::format("{}:{}: t: expected rows every {} s (the MPC step), got {} after {}", path,
                      line_no, rec.dt, v[0], rec.t.back()));
    }
    // The deck is interpolated between rows (DeckRecording::at), so its angles must be
    // continuous: a step of more than pi in 0.1 s is a wrap or a corrupt row, not a deck.
    if (!rec.x.empty()) {
      static constexpr std::array<const char*, 3> kAngle{"roll", "pitch", "yaw"};
      for (int a = 0; a < 3; ++a) {
        const double step = x(math::idx::kRoll + a) - rec.x.back()(math::idx::kRoll + a);
        if (std::abs(step) > std::numbers::pi) {
          throw ConfigError(fmt::format(
              "{}:{}: {}: expected a continuous (unwrapped) angle, changing by at most pi per "
              "row, got a step of {:.3f} rad",
              path, line_no, kAngle[static_cast<std::size_t>(a)], step));
        }
      }
    }
    rec.t.push_back(v[0]);
    rec.x.push_back(x);
  }
  if (rec.rows() < mpc::kHorizon + 2) {
    throw ConfigError(fmt::format("{}: expected at least {} data rows, got {}", path,
                                  mpc::kHorizon + 2, rec.rows()));
  }
  return rec;
}

math::Vector12 DeckRecording::at(double time) const {
  const double s = (time - t.front()) / dt;
  const int last = rows() - 1;
  if (s <= 0.0) return x.front();
  if (s >= last) return x.back();
  const int i = std::min(static_cast<int>(std::floor(s)), last - 1);
  const double a = s - i;
  const math::Vector12& x0 = x[static_cast<std::size_t>(i)];
  const math::Vector12& x1 = x[static_cast<std::size_t>(i) + 1];
  math::Vector12 out;
  // Pose: Catmull-Rom (cubic Hermite with central-difference tangents). The recorded
  // rates are not exactly the derivatives of the recorded pose (the Euler rates differ
  // by up to 0.1 rad/s), so the tangents come from the pose itself. Rates: linear.
  const math::Vector12& xm = x[static_cast<std::size_t>(std::max(i - 1, 0))];
  const math::Vector12& xp = x[static_cast<std::size_t>(std::min(i + 2, last))];
  const double h00 = 2 * a * a * a - 3 * a * a + 1, h10 = a * a * a - 2 * a * a + a;
  const double h01 = -2 * a * a * a + 3 * a * a, h11 = a * a * a - a * a;
  for (int j = 0; j < 6; ++j) {
    auto unwrap = [&](double v) {
      return j == 5 ? x0(j) + std::remainder(v - x0(j), 2.0 * std::numbers::pi) : v;
    };
    const double pm = unwrap(xm(j)), p0 = x0(j), p1 = unwrap(x1(j)), pp = unwrap(xp(j));
    const double m0 = 0.5 * (p1 - pm), m1 = 0.5 * (pp - p0);
    out(j) = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
    out(j + 6) = (1 - a) * x0(j + 6) + a * x1(j + 6);
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const auto idx =
      static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size()))) - 1;
  return v[idx];
}

}  // namespace deckland::app
