// The fallbacks of DESIGN.md §5 and Fig. 3: Descent -> Tracking (failed landing condition,
// debounced, or measurement timeout), Flare -> FOLLOW (pad missed or lost), FOLLOW ->
// NAVIGATION (USV lost), the minimum-altitude guard, abort counting and the terminal
// Aborted state.

#include <gtest/gtest.h>

#include "deckland/mission/state_machine.hpp"
#include "mission_harness.hpp"

namespace deckland::mission::test {
namespace {

InputFn with(InputFn base, std::function<void(MissionInput&)> mod) {
  return [base, mod](double t) {
    MissionInput in = base(t);
    mod(in);
    return in;
  };
}

const InputFn kDescending = [](double t) { return follow_input(t, 0.0, 3.0); };

// --- Descent -> Tracking -------------------------------------------------------------
TEST(FallbackDescent, EachFailingConditionAbortsAfterTheDebounce) {
  struct Case {
    const char* name;
    std::function<void(MissionInput&)> fail;
    Reason reason;
  };
  const Case cases[] = {
      {"pad too far", [](MissionInput& in) { in.p_w_uav.x() += 0.85; }, Reason::kPadTooFar},
      {"infeasible", [](MissionInput& in) { in.prediction_feasible = false; },
       Reason::kPredictionInfeasible},
      {"covariance", [](MissionInput& in) { in.pad_position_cov_trace_m2 = 0.3; },
       Reason::kCovarianceTooLarge},
      {"pad estimate NaN", [](MissionInput& in) { in.p_w_pad.y() = kNaN; }, Reason::kPadTooFar},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Harness h;
    h.drive_to(State::kDescent);
    const double t0 = h.t();
    const MissionOutput o = h.run_until_transition(2.0, with(kDescending, c.fail));
    ASSERT_TRUE(o.transitioned);
    EXPECT_EQ(o.event.from, State::kDescent);
    EXPECT_EQ(o.state, State::kTracking);
    EXPECT_EQ(o.event.reason, c.reason);
    EXPECT_NEAR(o.event.t_s - t0, h.params.landing_fail_debounce_s, 1e-9);
    EXPECT_EQ(o.event.aborted_landings, 1);
    EXPECT_EQ(h.sm.aborted_landings(), 1);
  }
}

TEST(FallbackDescent, HysteresisBetweenEntryAndExitThresholds) {
  Harness h;
  h.drive_to(State::kDescent);
  // 0.7 m off (entry 0.5, exit 0.8) and covariance 0.2 (entry 0.1, exit 0.25): the
  // descent continues.
  h.run_no_transition(2.0, with(kDescending, [](MissionInput& in) {
                        in.p_w_uav.x() += 0.7;
                        in.pad_position_cov_trace_m2 = 0.2;
                      }));
  EXPECT_EQ(h.sm.state(), State::kDescent);
}

TEST(FallbackDescent, DebounceRejectsChatter) {
  Harness h;
  h.drive_to(State::kDescent);
  // The distance estimate flickers beyond the exit radius for 0.28 s, then back for one
  // sample, repeatedly: never 0.3 s continuously, so no abort.
  for (int rep = 0; rep < 10; ++rep) {
    h.run_no_transition(0.28, with(kDescending, [](MissionInput& in) { in.p_w_uav.x() += 1.0; }));
    h.run_no_transition(kDt, kDescending);
  }
  EXPECT_EQ(h.sm.state(), State::kDescent);
  EXPECT_EQ(h.sm.aborted_landings(), 0);
  // Alternating every sample between two different failures still counts as failing.
  bool flip = false;
  const MissionOutput o = h.run_until_transition(1.0, [&flip](double t) {
    MissionInput in = follow_input(t, 0.0, 3.0);
    flip = !flip;
    if (flip) {
      in.prediction_feasible = false;
    } else {
      in.pad_position_cov_trace_m2 = 1.0;
    }
    return in;
  });
  EXPECT_EQ(o.state, State::kTracking);
}

TEST(FallbackDescent, MeasurementTimeout) {
  Harness h;
  h.drive_to(State::kDescent);
  const double t_meas = h.t();
  const MissionOutput o = h.run_until_transition(
      3.0, with(kDescending, [t_meas](MissionInput& in) { in.t_last_visual_s = t_meas; }));
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kMeasurementTimeout);
  EXPECT_GT(o.event.t_s - t_meas, h.params.descent_measurement_timeout_s);
  EXPECT_LE(o.event.t_s - t_meas, h.params.descent_measurement_timeout_s + kDt + 1e-9);
  EXPECT_EQ(h.sm.aborted_landings(), 1);
}

// --- Flare -> FOLLOW ---------------------------------------------------------------------
const InputFn kFlaring = [](double t) { return follow_input(t, 0.0, 0.5); };

TEST(FallbackFlare, PadMissed) {
  Harness h;
  h.drive_to(State::kFlare);
  // 0.6 m off: the feet still land on the pad (miss radius 0.65 m).
  h.run_no_transition(1.0, with(kFlaring, [](MissionInput& in) { in.p_w_uav.x() += 0.6; }));
  const double t0 = h.t();
  // 0.75 m off: a miss, but still over the pad (0.85 m), so no min-altitude climb.
  const MissionOutput o =
      h.run_until_transition(1.0, with(kFlaring, [](MissionInput& in) { in.p_w_uav.x() += 0.75; }));
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kPadMissed);
  EXPECT_NEAR(o.event.t_s - t0, h.params.landing_fail_debounce_s, 1e-9);
  EXPECT_EQ(h.sm.aborted_landings(), 1);
  EXPECT_EQ(o.phase, Phase::kFollow);
}

TEST(FallbackFlare, AnUncertainPredictionAbortsAfterTheDebounce) {
  Harness h;
  h.drive_to(State::kFlare);
  // Covariance between the entry (0.1) and exit (0.25) bounds: the flare goes on.
  h.run_no_transition(1.0,
                      with(kFlaring, [](MissionInput& in) { in.pad_position_cov_trace_m2 = 0.2; }));
  const double t0 = h.t();
  const MissionOutput o = h.run_until_transition(
      1.0, with(kFlaring, [](MissionInput& in) { in.pad_position_cov_trace_m2 = 0.4; }));
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kCovarianceTooLarge);
  EXPECT_NEAR(o.event.t_s - t0, h.params.landing_fail_debounce_s, 1e-9);
  EXPECT_EQ(h.sm.aborted_landings(), 1);
}

TEST(FallbackFlare, PadMissCheckedOnlyBelowItsHeight) {
  MissionParams p;
  p.flare_miss_height_m = 0.4;
  Harness h{p};
  h.drive_to(State::kFlare);
  // 0.75 m off at 0.5 m above the deck: above the miss height, no fallback...
  h.run_no_transition(1.0, with(kFlaring, [](MissionInput& in) { in.p_w_uav.x() += 0.75; }));
  // ...but at 0.3 m it is a miss.
  const MissionOutput o = h.run_until_transition(1.0, [](double t) {
    MissionInput in = follow_input(t, 0.75, 0.3);
    return in;
  });
  EXPECT_EQ(o.event.reason, Reason::kPadMissed);
}

TEST(FallbackFlare, PadLost) {
  Harness h;
  h.drive_to(State::kFlare);
  const double t_meas = h.t();
  const MissionOutput o = h.run_until_transition(
      3.0, with(kFlaring, [t_meas](MissionInput& in) { in.t_last_visual_s = t_meas; }));
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kPadLost);
  EXPECT_GT(o.event.t_s - t_meas, h.params.flare_measurement_timeout_s);
  EXPECT_LE(o.event.t_s - t_meas, h.params.flare_measurement_timeout_s + kDt + 1e-9);
  EXPECT_EQ(h.sm.aborted_landings(), 1);
}

// A suspected touchdown (the detector's votes, awaiting persistence) holds the flare's
// fallbacks: the pad-lost timeout passes without a transition; once the suspicion ends the
// fallback fires at once.
TEST(FallbackFlare, SuspectedTouchdownHoldsThePadLostFallback) {
  Harness h;
  h.drive_to(State::kFlare);
  const double t_meas = h.t();
  h.run_no_transition(h.params.flare_measurement_timeout_s + 0.5,
                      with(kFlaring, [t_meas](MissionInput& in) {
                        in.t_last_visual_s = t_meas;
                        in.touchdown_suspected = true;
                      }));
  const MissionOutput o = h.run_until_transition(
      0.1, with(kFlaring, [t_meas](MissionInput& in) { in.t_last_visual_s = t_meas; }));
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.event.reason, Reason::kPadLost);
  EXPECT_LE(o.event.t_s - t_meas, h.params.flare_measurement_timeout_s + 0.5 + 2 * kDt);
}

TEST(FallbackFlare, DeckFallingAwayReturnsToDescentWithHysteresis) {
  Harness h;
  h.drive_to(State::kFlare);
  // Between the flare height (1 m) and the exit height (2 m): stays in Flare.
  h.run_no_transition(1.0, [](double t) { return follow_input(t, 0.0, 1.9); });
  const MissionOutput o = h.step([](double t) { return follow_input(t, 0.0, 2.1); });
  EXPECT_EQ(o.state, State::kDescent);
  EXPECT_EQ(o.event.reason, Reason::kAboveFlareHeight);
  EXPECT_EQ(h.sm.aborted_landings(), 0);  // LANDING -> LANDING is not an abort
}

// --- FOLLOW -> NAVIGATION (the Fig. 3 cascade) -----------------------------------------
TEST(FallbackFollow, UsvLostGoesBackToGetAltitudeOrApproach) {
  for (State from : {State::kTracking, State::kTrackingStable}) {
    SCOPED_TRACE(to_string(from));
    Harness h;
    h.drive_to(from);
    const double t_meas = h.t();
    // At h_t (z = 8 m), 1.5 m off (not stable enough to enter Tracking stable, stable
    // enough to stay in it, too far to land): altitude not reached -> "UAV ready"? yes ->
    // Get altitude.
    const MissionOutput o = h.run_until_transition(
        5.0, with([](double t) { return follow_input(t, 1.5); },
                  [t_meas](MissionInput& in) { in.t_last_visual_s = t_meas; }));
    ASSERT_TRUE(o.transitioned);
    EXPECT_EQ(o.state, State::kGetAltitude);
    EXPECT_EQ(o.event.reason, Reason::kUsvLost);
    EXPECT_GT(o.event.t_s - t_meas, h.params.follow_visual_timeout_s);
    EXPECT_LE(o.event.t_s - t_meas, h.params.follow_visual_timeout_s + kDt + 1e-9);
  }
  // Near h_a: altitude (still) reached -> Approach. Without link -> Idle.
  Harness h;
  h.drive_to(State::kTracking);
  EXPECT_EQ(h.run_until_transition(5.0, [](double t) { return nav_input(t, 14.0); }).state,
            State::kApproach);
  Harness h2;
  h2.drive_to(State::kTracking);
  EXPECT_EQ(h2.run_until_transition(5.0,
                                    [](double t) {
                                      MissionInput in = nav_input(t, 8.0);
                                      in.uav_flying = false;
                                      return in;
                                    })
                .state,
            State::kIdle);
}

TEST(FallbackFollow, NotStableAboveIsDebouncedWithHysteresis) {
  Harness h;
  h.drive_to(State::kTrackingStable);
  // 1.5 m off: outside the entry radius (1 m) but inside the exit radius (2 m): stays.
  // (Landing conditions fail on the distance, so no descent either.)
  h.run_no_transition(2.0, [](double t) { return follow_input(t, 1.5); });
  // Beyond 2 m for 0.4 s (< 0.5 s debounce), then back: stays.
  h.run_no_transition(0.4, [](double t) { return follow_input(t, 2.5); });
  h.run_no_transition(kDt, [](double t) { return follow_input(t, 1.5); });
  const double t0 = h.t();
  const MissionOutput o =
      h.run_until_transition(2.0, [](double t) { return follow_input(t, 2.5); });
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kNotStableAbove);
  EXPECT_NEAR(o.event.t_s - t0, h.params.stable_exit_debounce_s, 1e-9);
  EXPECT_EQ(h.sm.aborted_landings(), 0);
}

// --- Minimum-altitude guard -------------------------------------------------------------
TEST(MinAltitudeGuard, ForcesAClimbInNavigationAndFollow) {
  const std::pair<State, InputFn> cases[] = {
      {State::kApproach, [](double t) { return nav_input(t, 2.9); }},
      {State::kTracking, [](double t) { return follow_input(t, 5.0, 1.5); }},  // z = 2.5 m
      {State::kTrackingStable, [](double t) { return follow_input(t, 0.0, 1.9); }},
  };
  for (const auto& [from, f] : cases) {
    SCOPED_TRACE(to_string(from));
    Harness h;
    h.drive_to(from);
    const MissionOutput o = h.step(f);
    ASSERT_TRUE(o.transitioned);
    EXPECT_EQ(o.state, State::kClimb);
    EXPECT_EQ(o.event.reason, Reason::kBelowMinAltitude);
    EXPECT_EQ(o.phase, Phase::kNavigation);
    EXPECT_EQ(h.sm.aborted_landings(), 0);
  }
}

TEST(MinAltitudeGuard, ExemptOverThePadInDescentAndFlareButNotBeside) {
  Harness h;
  h.drive_to(State::kDescent);
  // z = 2 m over the pad: the descent is meant to go there.
  h.run_no_transition(0.5, [](double t) { return follow_input(t, 0.0, 1.0 + 1e-6); });
  h.drive_to(State::kFlare);
  h.run_no_transition(0.5, [](double t) { return follow_input(t, 0.3, 0.4); });
  // Beside the pad (0.9 m > 0.85 m) and low: climb at once, before the debounced miss.
  const MissionOutput o = h.step([](double t) { return follow_input(t, 0.9, 0.4); });
  EXPECT_EQ(o.state, State::kClimb);
  EXPECT_EQ(o.event.reason, Reason::kBelowMinAltitude);
  EXPECT_EQ(h.sm.aborted_landings(), 1);  // LANDING -> Climb is an aborted landing
}

TEST(MinAltitudeGuard, NotInGetAltitudeWhichClimbsAnyway) {
  Harness h;
  h.drive_to(State::kGetAltitude);
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 1.0); });
  EXPECT_EQ(h.sm.state(), State::kGetAltitude);
}

TEST(MinAltitudeGuard, ClimbEndsAtTheMarginAndResumes) {
  // Visual still fresh: back to Tracking.
  Harness h;
  h.drive_to(State::kApproach);
  ASSERT_EQ(h.step([](double t) { return nav_input(t, 2.0); }).state, State::kClimb);
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 4.9); });           // < 3 + 2
  MissionOutput o = h.step([](double t) { return follow_input(t, 10.0, 4.1); });  // z = 5.1
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kSafeAltitudeRegained);
  // No visual: back to Get altitude.
  Harness h2;
  h2.drive_to(State::kApproach);
  ASSERT_EQ(h2.step([](double t) { return nav_input(t, 2.0); }).state, State::kClimb);
  o = h2.step([](double t) { return nav_input(t, 5.1); });
  EXPECT_EQ(o.state, State::kGetAltitude);
  // A NaN altitude never ends the climb.
  Harness h3;
  h3.drive_to(State::kApproach);
  ASSERT_EQ(h3.step([](double t) { return nav_input(t, 2.0); }).state, State::kClimb);
  h3.run_no_transition(1.0, [](double t) { return nav_input(t, kNaN); });
}

// --- Abort counting and terminal states -------------------------------------------------
TEST(AbortCounting, CountsEachLandingFallbackAndAbortsBeyondTheLimit) {
  MissionParams p;
  p.max_aborted_landings = 3;
  Harness h{p};
  h.drive_to(State::kDescent);
  for (int i = 1; i <= 3; ++i) {
    const MissionOutput o = h.run_until_transition(
        1.0, with(kDescending, [](MissionInput& in) { in.prediction_feasible = false; }));
    ASSERT_EQ(o.state, State::kTracking) << i;
    EXPECT_EQ(o.event.aborted_landings, i);
    h.drive_to(State::kDescent);
  }
  const MissionOutput o = h.run_until_transition(
      1.0, with(kDescending, [](MissionInput& in) { in.prediction_feasible = false; }));
  EXPECT_EQ(o.state, State::kAborted);
  EXPECT_EQ(o.event.reason, Reason::kTooManyAbortedLandings);
  EXPECT_EQ(o.event.aborted_landings, 4);
  EXPECT_EQ(o.phase, Phase::kNone);
  h.run_no_transition(1.0, [](double t) { return follow_input(t); });  // terminal
}

TEST(Terminal, MissionTimeout) {
  MissionParams p;
  p.mission_timeout_s = 3.0;
  Harness h{p};
  h.drive_to(State::kTracking);
  const double t_start = h.sm.mission_start_time_s();
  // Hovering 5 m off the pad: Tracking never becomes stable.
  const MissionOutput o =
      h.run_until_transition(10.0, [](double t) { return follow_input(t, 5.0); });
  EXPECT_EQ(o.state, State::kAborted);
  EXPECT_EQ(o.event.reason, Reason::kMissionTimeout);
  EXPECT_GT(o.event.t_s - t_start, 3.0);
  EXPECT_LE(o.event.t_s - t_start, 3.0 + kDt + 1e-9);
}

TEST(Cancel, WithdrawnRequestReturnsToIdleFromAnyState) {
  for (State s : {State::kGetAltitude, State::kApproach, State::kTracking, State::kTrackingStable,
                  State::kDescent, State::kFlare}) {
    SCOPED_TRACE(to_string(s));
    Harness h;
    h.drive_to(s);
    const MissionOutput o = h.step([](double t) {
      MissionInput in = follow_input(t, 0.0, 0.5);
      in.landing_requested = false;
      return in;
    });
    EXPECT_EQ(o.state, State::kIdle);
    EXPECT_EQ(o.event.reason, Reason::kLandingCancelled);
    EXPECT_EQ(h.sm.aborted_landings(), 0);
  }
}

TEST(EventLog, KeepsTheMostRecentInOrder) {
  EventLog log;
  for (std::size_t i = 0; i < EventLog::kCapacity + 10; ++i) {
    MissionEvent e;
    e.t_s = static_cast<double>(i);
    log.push(e);
  }
  EXPECT_EQ(log.total(), EventLog::kCapacity + 10);
  ASSERT_EQ(log.size(), EventLog::kCapacity);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_DOUBLE_EQ(log[i].t_s, static_cast<double>(i + 10));
  }
}

}  // namespace
}  // namespace deckland::mission::test

// --- Approach -> Aborted (USV not found) ---------------------------------------------------
namespace deckland::mission::test {
namespace {

/// In Approach over the boat (dxy east of the pad at h_a) with no visual ever.
MissionInput blind_over_boat(double t, double dxy) {
  MissionInput in = nav_input(t, 15.0);
  in.p_w_uav = kPad + Eigen::Vector3d(dxy, 0.0, 0.0);
  in.p_w_uav.z() = 15.0;
  return in;
}

TEST(FallbackApproach, OverTheBoatWithoutAVisualForTheTimeoutGivesUp) {
  Harness h;
  h.drive_to(State::kApproach);
  const double t0 = h.t();
  const MissionOutput o =
      h.run_until_transition(30.0, [](double t) { return blind_over_boat(t, 2.0); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kAborted);
  EXPECT_EQ(o.event.reason, Reason::kUsvNotFound);
  EXPECT_NEAR(o.event.t_s - t0, h.params.usv_search_timeout_s, 2 * kDt);
}

TEST(FallbackApproach, FarFromTheBoatOrWithARecentVisualItKeepsSearching) {
  Harness h;
  h.drive_to(State::kApproach);
  // Still flying toward the boat: no timeout, however long.
  h.run_no_transition(40.0, [](double t) { return blind_over_boat(t, 10.0); });
  // Over the boat with detections that are always 0.6 s old: too old to count as
  // acquired (0.5 s), but the sensors are not blind.
  h.run_no_transition(40.0, [](double t) {
    MissionInput in = blind_over_boat(t, 1.0);
    in.t_last_visual_s = t - 0.6;
    return in;
  });
  EXPECT_EQ(h.sm.state(), State::kApproach);
}

}  // namespace
}  // namespace deckland::mission::test
