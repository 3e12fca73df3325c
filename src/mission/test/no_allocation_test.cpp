// update() of the state machine and the touchdown detector, and evaluate_feasibility(),
// allocate nothing: the global operator new is replaced by a counting one in this binary.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "deckland/mission/feasibility.hpp"
#include "deckland/mission/state_machine.hpp"
#include "deckland/mission/touchdown_detector.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load()) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace deckland::mission {
namespace {

TEST(NoAllocation, UpdatesAndFeasibility) {
  MissionStateMachine sm(MissionParams{}, LandingProfile{});
  TouchdownDetector det;
  std::array<PadPredictionSample, 20> pred{};
  for (std::size_t k = 0; k < pred.size(); ++k) {
    pred[k].p_w_pad = Eigen::Vector3d(0.2 * static_cast<double>(k), 0.0, 1.0);
    pred[k].v_w_pad = Eigen::Vector3d(2.0, 0.0, 0.0);
    pred[k].euler_pad.setZero();
    pred[k].euler_rate_pad.setZero();
  }
  // The counter itself works.
  g_allocations = 0;
  g_counting = true;
  ::operator delete(::operator new(16));  // a direct call, which cannot be elided
  g_counting = false;
  ASSERT_EQ(g_allocations.load(), 1);

  g_allocations = 0;
  g_counting = true;
  int transitions = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.02 * k;
    MissionInput in;
    in.t_s = t;
    in.landing_requested = true;
    in.uav_flying = true;
    in.t_last_link_s = t;
    in.t_last_visual_s = k > 50 ? t : std::numeric_limits<double>::quiet_NaN();
    in.p_w_pad = Eigen::Vector3d(0.0, 0.0, 1.0);
    in.v_w_pad.setZero();
    // 15 m (approach), then h_t = 7 m above the deck, then a 1 m/s descent to the deck.
    const double z = k < 100 ? 15.0 : std::max(1.16, 8.0 - 0.02 * std::max(0, k - 300));
    in.p_w_uav = Eigen::Vector3d(0.0, 0.0, z);
    in.v_w_uav.setZero();
    in.pad_position_cov_trace_m2 = 0.05;
    in.prediction_feasible = evaluate_feasibility(pred, 0.1).feasible();
    in.touchdown_detected = k > 1500;
    transitions += sm.update(in).transitioned ? 1 : 0;
    TouchdownInput ti;
    ti.t_s = t;
    ti.thrust_cmd_n = 30.0;
    ti.specific_force_z_mps2 = 9.8;
    ti.range_m = 1.0;
    det.update(ti);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(transitions, 7);  // the loop really went Idle -> ... -> Landed
  EXPECT_EQ(sm.state(), State::kLanded);
}

}  // namespace
}  // namespace deckland::mission
