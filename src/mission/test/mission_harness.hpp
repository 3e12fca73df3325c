#pragma once
// Synthetic inputs for the state-machine tests: a pad at a fixed place, the UAV placed
// relative to it, every signal fresh unless a test changes it.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "deckland/mission/state_machine.hpp"

namespace deckland::mission::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kDt = 0.02;  // 50 Hz, the FOLLOW/LANDING planner rate (§5.3)

/// Pad centre (deck surface) in W: 1 m above the mean sea, 30 m east.
inline const Eigen::Vector3d kPad{30.0, 0.0, 1.0};

/// NAVIGATION-style input: the USV known over the link only (no visual), UAV at z.
inline MissionInput nav_input(double t, double z) {
  MissionInput in;
  in.t_s = t;
  in.landing_requested = true;
  in.uav_flying = true;
  in.p_w_uav = {0.0, 0.0, z};
  in.v_w_uav.setZero();
  in.p_w_pad = kPad;
  in.v_w_pad.setZero();
  in.pad_position_cov_trace_m2 = 2.0;  // GNSS only: large
  in.t_last_link_s = t;
  in.t_last_visual_s = kNaN;
  in.prediction_feasible = true;
  return in;
}

/// FOLLOW/LANDING-style input: visual fresh, the UAV dxy east of the pad centre, h above
/// the deck, with horizontal relative speed v_rel, a good covariance.
inline MissionInput follow_input(double t, double dxy = 0.0, double h = 7.0, double v_rel = 0.0) {
  MissionInput in = nav_input(t, kPad.z() + h);
  in.p_w_uav = kPad + Eigen::Vector3d(dxy, 0.0, h);
  in.v_w_pad = {2.0, 0.0, 0.0};
  in.v_w_uav = in.v_w_pad + Eigen::Vector3d(v_rel, 0.0, 0.0);
  in.pad_position_cov_trace_m2 = 0.05;
  in.t_last_visual_s = t;
  return in;
}

using InputFn = std::function<MissionInput(double t)>;

/// Steps a machine at kDt with integer-indexed times (no drift).
/// The landing profile of these tests: Table 3's, with the flare at 1 m (the heights the
/// tests fly are built around it).
inline LandingProfile test_profile() {
  LandingProfile p;
  p.flare_height_m = 1.0;
  return p;
}

struct Harness {
  MissionParams params{};
  LandingProfile profile = test_profile();
  MissionStateMachine sm{params, profile};
  long k = 0;
  double t() const { return static_cast<double>(k) * kDt; }

  MissionOutput step(const InputFn& f) {
    MissionOutput out = sm.update(f(t()));
    ++k;
    return out;
  }
  /// Steps for up to `duration` seconds; stops after the first transition and returns it.
  MissionOutput run_until_transition(double duration, const InputFn& f) {
    const long n = static_cast<long>(std::lround(duration / kDt));
    MissionOutput out;
    for (long i = 0; i <= n; ++i) {
      out = step(f);
      if (out.transitioned) return out;
    }
    return out;
  }
  /// Steps exactly `duration` seconds; fails the test on any transition.
  void run_no_transition(double duration, const InputFn& f) {
    const long n = static_cast<long>(std::lround(duration / kDt));
    for (long i = 0; i < n; ++i) {
      const MissionOutput out = step(f);
      ASSERT_FALSE(out.transitioned)
          << "unexpected " << to_string(out.event.from) << " -> " << to_string(out.event.to) << " ("
          << to_string(out.event.reason) << ") at t=" << out.event.t_s;
    }
  }

  /// Drives the machine along the nominal path until it is in `target` (one of the
  /// states of the nominal sequence).
  void drive_to(State target) {
    auto at = [this](State s) { return sm.state() == s; };
    auto expect_to = [this](double d, const InputFn& f, State s) {
      const MissionOutput o = run_until_transition(d, f);
      ASSERT_TRUE(o.transitioned) << "never left " << to_string(sm.state());
      ASSERT_EQ(o.state, s) << to_string(o.state);
    };
    const State order[] = {State::kIdle,     State::kGetAltitude,    State::kApproach,
                           State::kTracking, State::kTrackingStable, State::kDescent,
                           State::kFlare,    State::kLanded};
    for (State s : order) {
      if (at(target)) return;
      switch (sm.state()) {
        case State::kIdle:
          expect_to(
              1.0, [](double t) { return nav_input(t, 15.0); }, State::kGetAltitude);
          break;
        case State::kGetAltitude:
          expect_to(
              1.0, [](double t) { return nav_input(t, 15.0); }, State::kApproach);
          break;
        case State::kApproach:
          expect_to(
              1.0, [](double t) { return follow_input(t, 20.0, 14.0); }, State::kTracking);
          break;
        case State::kTracking:
          expect_to(
              5.0, [](double t) { return follow_input(t); }, State::kTrackingStable);
          break;
        case State::kTrackingStable:
          expect_to(
              5.0, [](double t) { return follow_input(t); }, State::kDescent);
          break;
        case State::kDescent:
          expect_to(
              1.0, [](double t) { return follow_input(t, 0.0, 0.9); }, State::kFlare);
          break;
        case State::kFlare: {
          auto f = [](double t) {
            MissionInput in = follow_input(t, 0.0, 0.16);
            in.touchdown_detected = true;
            return in;
          };
          expect_to(1.0, f, State::kLanded);
          break;
        }
        default:
          FAIL() << "drive_to from " << to_string(sm.state());
      }
      (void)s;
      if (::testing::Test::HasFatalFailure()) return;
    }
    ASSERT_TRUE(at(target));
  }
};

}  // namespace deckland::mission::test
