// Every transition of Fig. 3 (paper §4.2) with synthetic inputs: one test per guard, the
// full nominal sequence, NaN handling and parameter validation.

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "deckland/mission/state_machine.hpp"
#include "mission_harness.hpp"

namespace deckland::mission::test {
namespace {

TEST(MissionParams, DefaultsAreValidAndMatchTable3) {
  const MissionParams p;
  const LandingProfile profile;
  EXPECT_NO_THROW(p.validate(profile));
  EXPECT_DOUBLE_EQ(profile.approach_altitude_m, 15.0);           // h_a, Table 3
  EXPECT_DOUBLE_EQ(profile.tracking_altitude_m, 7.0);            // h_t, Table 3
  EXPECT_DOUBLE_EQ(profile.landing_approach_velocity_mps, 1.0);  // v_la, Table 3
  EXPECT_DOUBLE_EQ(profile.flare_approach_velocity_mps, 0.5);    // v_fa, Table 3
}

TEST(LandingProfile, EveryFieldHasOneRange) {
  for (const LandingProfileField& f : kLandingProfileFields) {
    LandingProfile p;
    EXPECT_GE(p.*f.member, f.lo) << f.key;  // the default is inside its range
    EXPECT_LE(p.*f.member, f.hi) << f.key;
    for (const double bad : {f.lo - 1e-3 * (f.hi - f.lo), f.hi * 1.01, kNaN}) {
      p.*f.member = bad;
      EXPECT_THROW(p.validate(), std::invalid_argument) << f.key << " = " << bad;
      EXPECT_THROW(MissionStateMachine(MissionParams{}, p), std::invalid_argument) << f.key;
    }
  }
}

TEST(MissionParams, RejectsBadValues) {
  const std::vector<std::function<void(MissionParams&)>> bad = {
      [](MissionParams& p) { p.link_timeout_s = 0.0; },
      [](MissionParams& p) { p.link_timeout_s = kNaN; },
      [](MissionParams& p) { p.altitude_exit_tolerance_m = 0.4; },  // < entry 0.5
      [](MissionParams& p) { p.stable_exit_radius_m = 0.9; },
      [](MissionParams& p) { p.stable_exit_speed_mps = 0.1; },
      [](MissionParams& p) { p.landing_radius_m = 1.5; },  // > stable radius
      [](MissionParams& p) { p.landing_exit_radius_m = 0.4; },
      [](MissionParams& p) { p.covariance_trace_exit_m2 = 0.05; },
      [](MissionParams& p) { p.flare_exit_height_m = 0.7; },  // below the flare height
      [](MissionParams& p) { p.flare_exit_height_m = 8.0; },  // above h_t
      [](MissionParams& p) { p.min_altitude_m = 14.0; },      // h_a below min alt + margin
      [](MissionParams& p) { p.min_altitude_m = kNaN; },
      [](MissionParams& p) { p.max_aborted_landings = -1; },
      [](MissionParams& p) { p.mission_timeout_s = 0.0; },
      [](MissionParams& p) { p.stable_hold_s = -1.0; },
      [](MissionParams& p) { p.follow_visual_timeout_s = 0.1; },  // < acquire timeout
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    MissionParams p;
    bad[i](p);
    EXPECT_THROW(MissionStateMachine(p, LandingProfile{}), std::invalid_argument) << "case " << i;
  }
}

TEST(MissionState, PhaseOfEveryState) {
  EXPECT_EQ(phase_of(State::kIdle), Phase::kNone);
  EXPECT_EQ(phase_of(State::kGetAltitude), Phase::kNavigation);
  EXPECT_EQ(phase_of(State::kApproach), Phase::kNavigation);
  EXPECT_EQ(phase_of(State::kClimb), Phase::kNavigation);
  EXPECT_EQ(phase_of(State::kTracking), Phase::kFollow);
  EXPECT_EQ(phase_of(State::kTrackingStable), Phase::kFollow);
  EXPECT_EQ(phase_of(State::kDescent), Phase::kLanding);
  EXPECT_EQ(phase_of(State::kFlare), Phase::kLanding);
  EXPECT_EQ(phase_of(State::kLanded), Phase::kLanding);
  EXPECT_EQ(phase_of(State::kAborted), Phase::kNone);
  EXPECT_EQ(to_string(State::kTrackingStable), "tracking_stable");
  EXPECT_EQ(to_string(Phase::kFollow), "FOLLOW");
  EXPECT_EQ(to_string(Reason::kPadMissed), "pad_missed");
}

// The whole nominal sequence Idle -> ... -> Landed, with the events it logs.
TEST(MissionStateMachine, NominalSequenceToLanded) {
  Harness h;
  EXPECT_EQ(h.sm.state(), State::kIdle);
  h.drive_to(State::kLanded);
  ASSERT_EQ(h.sm.state(), State::kLanded);
  const State expected[] = {State::kIdle,     State::kGetAltitude,    State::kApproach,
                            State::kTracking, State::kTrackingStable, State::kDescent,
                            State::kFlare,    State::kLanded};
  const Reason reasons[] = {Reason::kUavReady,          Reason::kAltitudeReached,
                            Reason::kUsvVisible,        Reason::kStableAbove,
                            Reason::kLandingConditions, Reason::kFlareHeightReached,
                            Reason::kTouchdown};
  const EventLog& log = h.sm.events();
  ASSERT_EQ(log.size(), 7u);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].from, expected[i]) << i;
    EXPECT_EQ(log[i].to, expected[i + 1]) << i;
    EXPECT_EQ(log[i].reason, reasons[i]) << i;
    if (i > 0) {
      EXPECT_GE(log[i].t_s, log[i - 1].t_s);
    }
  }
  EXPECT_EQ(h.sm.aborted_landings(), 0);
  EXPECT_EQ(h.sm.phase(), Phase::kLanding);
  // Terminal: nothing moves it any more, not even a cancelled request.
  h.run_no_transition(1.0, [](double t) {
    MissionInput in = follow_input(t, 5.0, 0.0);
    in.landing_requested = false;
    return in;
  });
  EXPECT_EQ(h.sm.state(), State::kLanded);
}

// --- UAV ready ------------------------------------------------------------------------
TEST(GuardUavReady, NeedsRequestFlyingAndFreshLink) {
  Harness h;
  h.run_no_transition(0.5, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.landing_requested = false;
    return in;
  });
  h.run_no_transition(0.5, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.uav_flying = false;
    return in;
  });
  h.run_no_transition(0.5, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_link_s = kNaN;  // never received
    return in;
  });
  // Stale link: the last message 1.02 s old (> link_timeout_s = 1 s).
  h.run_no_transition(0.5, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_link_s = t - 1.02;
    return in;
  });
  EXPECT_EQ(h.sm.state(), State::kIdle);
  EXPECT_TRUE(std::isnan(h.sm.mission_start_time_s()));
  // 0.98 s old is still fresh.
  const MissionOutput o = h.step([](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_link_s = t - 0.98;
    return in;
  });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.event.from, State::kIdle);
  EXPECT_EQ(o.state, State::kGetAltitude);
  EXPECT_EQ(o.event.reason, Reason::kUavReady);
  EXPECT_EQ(o.phase, Phase::kNavigation);
  EXPECT_DOUBLE_EQ(h.sm.mission_start_time_s(), o.event.t_s);
}

TEST(GuardUavReady, GetAltitudeFallsBackToIdleWhenLinkLost) {
  Harness h;
  h.drive_to(State::kGetAltitude);
  const double t_link = h.t();
  // Far from h_a (so it stays in Get altitude) with the link frozen at t_link.
  auto f = [t_link](double t) {
    MissionInput in = nav_input(t, 5.0);
    in.t_last_link_s = t_link;
    return in;
  };
  const MissionOutput o = h.run_until_transition(2.0, f);
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kIdle);
  EXPECT_EQ(o.event.reason, Reason::kUavNotReady);
  EXPECT_GT(o.event.t_s - t_link, h.params.link_timeout_s);
  EXPECT_LE(o.event.t_s - t_link, h.params.link_timeout_s + kDt + 1e-9);
}

// --- Altitude reached -----------------------------------------------------------------
TEST(GuardAltitudeReached, ToleranceBoundary) {
  Harness h;
  h.drive_to(State::kGetAltitude);
  // 0.55 m off h_a = 15 m: not reached (tolerance 0.5 m).
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 15.55); });
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 14.45); });
  const MissionOutput o = h.step([](double t) { return nav_input(t, 14.55); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kApproach);
  EXPECT_EQ(o.event.reason, Reason::kAltitudeReached);
}

TEST(GuardAltitudeReached, ApproachHysteresisAndFallback) {
  Harness h;
  h.drive_to(State::kApproach);
  // Within the exit tolerance (2 m) Approach holds even though |z - h_a| > 0.5.
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 13.1); });
  const MissionOutput o = h.step([](double t) { return nav_input(t, 12.9); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kGetAltitude);
  EXPECT_EQ(o.event.reason, Reason::kAltitudeLost);
}

TEST(GuardAltitudeReached, ApproachWithoutLinkHandsBack) {
  Harness h;
  h.drive_to(State::kApproach);
  const MissionOutput o = h.run_until_transition(2.0, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_link_s = kNaN;
    return in;
  });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kIdle);
  EXPECT_EQ(o.event.reason, Reason::kUavNotReady);
}

// --- USV visible ----------------------------------------------------------------------
TEST(GuardUsvVisible, NeedsARecentVisualMeasurement) {
  Harness h;
  h.drive_to(State::kApproach);
  h.run_no_transition(1.0, [](double t) { return nav_input(t, 15.0); });  // no visual ever
  // A measurement 0.52 s old (acquire timeout 0.5 s) is not "acquired".
  h.run_no_transition(1.0, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_visual_s = t - 0.52;
    return in;
  });
  // A measurement stamped in the future is not trusted either.
  h.run_no_transition(1.0, [](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_visual_s = t + 0.1;
    return in;
  });
  const MissionOutput o = h.step([](double t) {
    MissionInput in = nav_input(t, 15.0);
    in.t_last_visual_s = t - 0.48;
    return in;
  });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTracking);
  EXPECT_EQ(o.event.reason, Reason::kUsvVisible);
  EXPECT_EQ(o.phase, Phase::kFollow);
}

// --- UAV stable above -----------------------------------------------------------------
TEST(GuardStableAbove, HeldForTheHoldTime) {
  Harness h;
  h.drive_to(State::kTracking);
  const double t0 = h.t();
  const MissionOutput o = h.run_until_transition(3.0, [](double t) { return follow_input(t); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kTrackingStable);
  EXPECT_EQ(o.event.reason, Reason::kStableAbove);
  EXPECT_NEAR(o.event.t_s - t0, h.params.stable_hold_s, 1e-9);
}

TEST(GuardStableAbove, EachConditionBlocks) {
  struct Case {
    const char* name;
    double dxy, h, v_rel;
  };
  // Just outside each entry threshold (radius 1 m, height 7 +- 1 m, speed 0.5 m/s).
  const Case cases[] = {{"radius", 1.05, 7.0, 0.0},
                        {"too high", 0.0, 8.05, 0.0},
                        {"too low", 0.0, 5.95, 0.0},
                        {"speed", 0.0, 7.0, 0.55}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Harness h;
    h.drive_to(State::kTracking);
    h.run_no_transition(3.0, [&c](double t) { return follow_input(t, c.dxy, c.h, c.v_rel); });
    EXPECT_FALSE(h.sm.guards().stable_above);
    // Just inside: it goes.
    const MissionOutput o = h.run_until_transition(2.0, [&c](double t) {
      return follow_input(t, c.dxy * 0.9, 7.0 + (c.h - 7.0) * 0.9, c.v_rel * 0.9);
    });
    EXPECT_EQ(o.state, State::kTrackingStable);
  }
}

TEST(GuardStableAbove, HoldTimerRestartsWhenTheConditionBreaks) {
  Harness h;
  h.drive_to(State::kTracking);
  // 0.8 s stable, one sample out, 0.8 s stable: never 1 s continuously.
  h.run_no_transition(0.8, [](double t) { return follow_input(t); });
  h.run_no_transition(kDt, [](double t) { return follow_input(t, 3.0); });
  h.run_no_transition(0.8, [](double t) { return follow_input(t); });
  EXPECT_EQ(h.sm.state(), State::kTracking);
}

// --- Landing conditions ----------------------------------------------------------------
TEST(GuardLandingConditions, AllHeldStartTheDescent) {
  Harness h;
  h.drive_to(State::kTrackingStable);
  const double t0 = h.t();
  const MissionOutput o = h.run_until_transition(3.0, [](double t) { return follow_input(t); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kDescent);
  EXPECT_EQ(o.event.reason, Reason::kLandingConditions);
  EXPECT_EQ(o.phase, Phase::kLanding);
  EXPECT_NEAR(o.event.t_s - t0, h.params.landing_hold_s, 1e-9);
}

TEST(GuardLandingConditions, PadDistanceBlocks) {
  Harness h;
  h.drive_to(State::kTrackingStable);
  h.run_no_transition(3.0, [](double t) { return follow_input(t, 0.55); });  // radius 0.5 m
  EXPECT_FALSE(h.sm.guards().pad_close);
  EXPECT_TRUE(h.sm.guards().prediction_feasible);
  EXPECT_TRUE(h.sm.guards().covariance_ok);
  EXPECT_EQ(h.run_until_transition(1.0, [](double t) { return follow_input(t, 0.45); }).state,
            State::kDescent);
}

TEST(GuardLandingConditions, InfeasiblePredictionBlocks) {
  Harness h;
  h.drive_to(State::kTrackingStable);
  h.run_no_transition(3.0, [](double t) {
    MissionInput in = follow_input(t);
    in.prediction_feasible = false;
    return in;
  });
  EXPECT_FALSE(h.sm.guards().prediction_feasible);
  EXPECT_TRUE(h.sm.guards().pad_close);
}

TEST(GuardLandingConditions, CovarianceBlocks) {
  Harness h;
  h.drive_to(State::kTrackingStable);
  auto cov = [](double c) {
    return [c](double t) {
      MissionInput in = follow_input(t);
      in.pad_position_cov_trace_m2 = c;
      return in;
    };
  };
  h.run_no_transition(3.0, cov(0.11));  // limit 0.1 m^2
  EXPECT_FALSE(h.sm.guards().covariance_ok);
  EXPECT_EQ(h.run_until_transition(1.0, cov(0.09)).state, State::kDescent);
}

// --- Flare height reached --------------------------------------------------------------
TEST(GuardFlareHeight, ThresholdAboveTheDeck) {
  Harness h;
  h.drive_to(State::kDescent);
  h.run_no_transition(1.0, [](double t) { return follow_input(t, 0.0, 1.05); });  // 1 m
  // The height above the deck comes from the explicit estimate when given.
  h.run_no_transition(0.2, [](double t) {
    MissionInput in = follow_input(t, 0.0, 0.5);
    in.height_above_deck_m = 1.2;
    return in;
  });
  const MissionOutput o = h.step([](double t) { return follow_input(t, 0.0, 0.95); });
  ASSERT_TRUE(o.transitioned);
  EXPECT_EQ(o.state, State::kFlare);
  EXPECT_EQ(o.event.reason, Reason::kFlareHeightReached);
}

TEST(GuardFlareHeight, NotWhileALandingConditionFails) {
  Harness h;
  h.drive_to(State::kDescent);
  // Infeasible for less than the debounce: no abort yet, but no flare either.
  h.run_no_transition(0.2, [](double t) {
    MissionInput in = follow_input(t, 0.0, 0.9);
    in.prediction_feasible = false;
    return in;
  });
  EXPECT_EQ(h.sm.state(), State::kDescent);
}

// --- Touchdown -------------------------------------------------------------------------
TEST(GuardTouchdown, OnlyInFlare) {
  Harness h;
  h.drive_to(State::kDescent);
  h.run_no_transition(0.5, [](double t) {
    MissionInput in = follow_input(t, 0.0, 1.5);
    in.touchdown_detected = true;  // ignored outside Flare (Fig. 3)
    return in;
  });
  h.drive_to(State::kFlare);
  h.run_no_transition(0.5, [](double t) { return follow_input(t, 0.0, 0.3); });
  const MissionOutput o = h.step([](double t) {
    MissionInput in = follow_input(t, 0.0, 0.15);
    in.touchdown_detected = true;
    return in;
  });
  EXPECT_EQ(o.state, State::kLanded);
  EXPECT_EQ(o.event.reason, Reason::kTouchdown);
}

// --- NaN inputs: never crash, never advance -------------------------------------------
// For each forward transition, the input that would take it, with one needed field
// replaced by NaN: the machine must stay.
TEST(MissionNaN, NeverAdvancesOnNaN) {
  struct Case {
    State from;
    const char* field;
    InputFn f;
  };
  auto nan_pos = [](MissionInput in) {
    in.p_w_uav.setConstant(kNaN);
    return in;
  };
  const std::vector<Case> cases = {
      {State::kGetAltitude, "p_w_uav", [&](double t) { return nan_pos(nav_input(t, 15.0)); }},
      {State::kGetAltitude, "p_w_uav.z",
       [](double t) {
         MissionInput in = nav_input(t, 15.0);
         in.p_w_uav.z() = kNaN;
         return in;
       }},
      {State::kIdle, "t_last_link_s",
       [](double t) {
         MissionInput in = nav_input(t, 15.0);
         in.t_last_link_s = kNaN;
         return in;
       }},
      {State::kApproach, "t_last_visual_s",
       [](double t) { return nav_input(t, 15.0); }},  // visual NaN by default
      {State::kTracking, "p_w_pad",
       [](double t) {
         MissionInput in = follow_input(t);
         in.p_w_pad.setConstant(kNaN);
         return in;
       }},
      {State::kTracking, "v_w_pad",
       [](double t) {
         MissionInput in = follow_input(t);
         in.v_w_pad.x() = kNaN;
         return in;
       }},
      {State::kTracking, "v_w_uav",
       [](double t) {
         MissionInput in = follow_input(t);
         in.v_w_uav.y() = kNaN;
         return in;
       }},
      {State::kTracking, "p_w_uav", [&](double t) { return nan_pos(follow_input(t)); }},
      {State::kTrackingStable, "cov",
       [](double t) {
         MissionInput in = follow_input(t);
         in.pad_position_cov_trace_m2 = kNaN;
         return in;
       }},
      {State::kTrackingStable, "p_w_pad.x",
       [](double t) {
         MissionInput in = follow_input(t);
         in.p_w_pad.x() = kNaN;
         return in;
       }},
      {State::kDescent, "height",
       [](double t) {
         MissionInput in = follow_input(t, 0.0, 0.9);
         in.p_w_uav.z() = kNaN;  // explicit height NaN too: height unknown
         return in;
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.from)) + " with NaN " + c.field);
    Harness h;
    h.drive_to(c.from);
    ASSERT_EQ(h.sm.state(), c.from);
    for (int i = 0; i < 150; ++i) {
      const MissionOutput o = h.step(c.f);
      EXPECT_EQ(o.status, UpdateStatus::kOk);
      if (o.transitioned) {
        // Backing off (a fallback) is allowed; going forward is not.
        const int from = static_cast<int>(o.event.from), to = static_cast<int>(o.event.to);
        EXPECT_TRUE(to < from || o.event.to == State::kIdle || o.event.to == State::kClimb)
            << to_string(o.event.from) << " -> " << to_string(o.event.to);
        break;
      }
    }
  }
}

TEST(MissionNaN, InvalidOrBackwardTimeIsIgnored) {
  Harness h;
  MissionInput in = nav_input(kNaN, 15.0);
  MissionOutput o = h.sm.update(in);
  EXPECT_EQ(o.status, UpdateStatus::kInvalidTime);
  EXPECT_FALSE(o.transitioned);
  in.t_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(h.sm.update(in).status, UpdateStatus::kInvalidTime);
  in = nav_input(5.0, 15.0);
  in.landing_requested = false;
  EXPECT_EQ(h.sm.update(in).status, UpdateStatus::kOk);
  in = nav_input(4.0, 15.0);  // back in time, otherwise ready
  o = h.sm.update(in);
  EXPECT_EQ(o.status, UpdateStatus::kTimeWentBackwards);
  EXPECT_EQ(o.state, State::kIdle);
  EXPECT_EQ(h.sm.update(nav_input(5.0, 15.0)).state, State::kGetAltitude);  // equal time ok
}

TEST(MissionNaN, AllNaNInputNeverCrashesInAnyState) {
  const State states[] = {State::kIdle,     State::kGetAltitude,    State::kApproach,
                          State::kTracking, State::kTrackingStable, State::kDescent,
                          State::kFlare};
  for (State s : states) {
    Harness h;
    h.drive_to(s);
    MissionInput in;  // everything NaN / false
    in.t_s = h.t();
    in.landing_requested = true;
    const MissionOutput o = h.sm.update(in);
    EXPECT_EQ(o.status, UpdateStatus::kOk);
    if (o.transitioned) {
      EXPECT_LT(static_cast<int>(o.event.to), static_cast<int>(s)) << to_string(s);
    }
  }
}

TEST(MissionStateMachine, ResetClearsEverything) {
  Harness h;
  h.drive_to(State::kDescent);
  h.sm.reset();
  EXPECT_EQ(h.sm.state(), State::kIdle);
  EXPECT_EQ(h.sm.events().size(), 0u);
  EXPECT_EQ(h.sm.aborted_landings(), 0);
  EXPECT_TRUE(std::isnan(h.sm.mission_start_time_s()));
  // A fresh start at an earlier time is accepted after reset.
  EXPECT_EQ(h.sm.update(nav_input(0.0, 15.0)).state, State::kGetAltitude);
}

}  // namespace
}  // namespace deckland::mission::test
