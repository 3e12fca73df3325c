#pragma once
/// @file
/// Parameters of the landing state machine: one field per guard threshold of Fig. 3
/// (paper §4.2) and per fallback of DESIGN.md §5, each with its unit, default and the
/// reason for the default. Heights are world z (ENU, z = 0 the undisturbed sea surface,
/// DESIGN.md §2) unless they say "above the deck"; "above the deck" is the UAV's centre
/// of gravity above the pad surface.
///
/// Entry thresholds have a looser exit twin (hysteresis) and exits are debounced, so
/// estimate noise near a threshold does not make the machine chatter.

#include <limits>

#include "deckland/mission/landing_profile.hpp"

namespace deckland::mission {

struct MissionParams {
  // h_a, h_t and the flare height are the landing profile's (landing_profile.hpp).

  // --- UAV ready (Idle -> Get altitude) -------------------------------------------------
  /// USV link data older than this is "not received" [s]. 1 s is ten messages of a 10 Hz
  /// GNSS/IMU stream: survives a burst of packet loss, but not a dead link.
  double link_timeout_s = 1.0;

  // --- Altitude reached (Get altitude -> Approach) --------------------------------------
  /// |z - h_a| below this counts as reached [m]. 0.5 m is a few times the MPC's
  /// point-tracking error and 3 % of h_a; the approach does not need more.
  double altitude_tolerance_m = 0.5;
  /// Approach falls back to Get altitude only beyond this [m] (hysteresis: 4x the entry
  /// tolerance, so altitude tracking error during the approach never trips it).
  double altitude_exit_tolerance_m = 2.0;

  // --- USV visible (Approach -> Tracking) -----------------------------------------------
  /// A visual (AprilTag or UVDAR) measurement no older than this is "acquired" [s]. The
  /// detectors run at 10 Hz or faster, so 0.5 s is a detection within the last 5 frames.
  double visual_acquire_timeout_s = 0.5;
  /// In FOLLOW the USV counts as lost only after this long without a visual measurement
  /// [s]. The predictor bridges short occlusions; after ~3 s the GNSS-only estimate (with
  /// its metre-level vertical error, DESIGN.md §8) is no longer good enough to follow at
  /// h_t, so go back to NAVIGATION.
  double follow_visual_timeout_s = 3.0;

  // --- USV not found (Approach -> Aborted) ----------------------------------------------
  /// In Approach, within this horizontal distance of the estimated pad, the UAV is over the
  /// boat [m]. 5 m at h_a = 15 m is 18 deg off the camera axis: inside the D435's 21 deg
  /// vertical half field of view, so the tag is in the image.
  double usv_search_radius_m = 5.0;
  /// Over the boat in Approach without a single visual measurement for this long, the
  /// visual sensors cannot see the boat (fog, spray on both, a failed camera): the state
  /// machine gives up (Aborted) and the pilot holds at a safe height [s]. The detectors run
  /// at 10 Hz or faster and acquire within a second when they work; 20 s outlasts a 3 s
  /// occlusion and a few aborted re-acquisitions, and leaves the hold inside a 120 s
  /// mission.
  double usv_search_timeout_s = 20.0;

  // --- UAV stable above (Tracking -> Tracking stable) ------------------------------------
  /// Horizontal distance UAV-pad centre to enter [m]. 1 m: above the 2.5 x 1.7 m pad.
  double stable_radius_m = 1.0;
  /// ... and to leave Tracking stable [m] (hysteresis, 2x).
  double stable_exit_radius_m = 2.0;
  /// |height above deck - h_t| to enter [m]. 1 m: the UAV follows a deck that heaves
  /// ~1 m (Moderate sea), so the tracking error in height is of that order.
  double stable_height_tolerance_m = 1.0;
  /// ... and to leave [m] (hysteresis, 2x).
  double stable_height_exit_tolerance_m = 2.0;
  /// Horizontal UAV-pad relative speed to enter [m/s]. 0.5 m/s: half of v_la; the
  /// vertical relative speed is not used because the deck heave makes it oscillate.
  double stable_speed_mps = 0.5;
  /// ... and to leave [m/s] (hysteresis, 2x).
  double stable_exit_speed_mps = 1.0;
  /// The stable condition must hold continuously this long [s]: 1 s is several periods
  /// of the position loop (kp 6, kv 3: ~0.4 s) so a pass through the region is not "stable".
  double stable_hold_s = 1.0;
  /// Tracking stable -> Tracking only after the exit condition held this long [s].
  double stable_exit_debounce_s = 0.5;

  // --- Landing conditions (Tracking stable -> Descent; Descent -> Tracking) ---------------
  /// Horizontal distance to the pad centre to start the descent [m]. 0.5 m is well
  /// inside the 0.85 m half-width of the 1.7 m-wide pad.
  double landing_radius_m = 0.5;
  /// Descent falls back to Tracking beyond this [m] (hysteresis). 0.8 m: just inside the
  /// pad's 0.85 m half-width; further out a touchdown would miss the pad's short side.
  double landing_exit_radius_m = 0.8;
  /// Trace of the estimated 3x3 pad position covariance to start [m^2]. 0.1 m^2 is
  /// sigma ~0.18 m per axis, about 1.6x the paper's estimator RMSE of 0.116 m (§5.2).
  double covariance_trace_max_m2 = 0.1;
  /// ... and to abort the descent [m^2]. 0.25 m^2: sigma ~0.29 m, 3 sigma = the pad
  /// half-width.
  double covariance_trace_exit_m2 = 0.25;
  /// All landing conditions must hold continuously this long to start [s]. 0.5 s: 25
  /// planner cycles at 50 Hz, so a single lucky sample does not start a landing.
  double landing_hold_s = 0.5;
  /// A failing landing condition aborts the descent only after failing continuously
  /// this long [s]. 0.3 s (15 cycles at 50 Hz) rejects estimate noise; at v_la = 1 m/s it
  /// costs 0.3 m of descent.
  double landing_fail_debounce_s = 0.3;
  /// Descent -> Tracking when no visual measurement arrived within this [s]. 1 s is half
  /// the 2 s MPC horizon the prediction is already trusted over (§5.3), 1 m at v_la.
  double descent_measurement_timeout_s = 1.0;

  // --- Flare height reached (Descent -> Flare): LandingProfile::flare_height_m -----------
  /// Flare -> Descent when the height above the deck exceeds this [m] (hysteresis: a
  /// deck falling away in a wave trough must not flip the state at 1 m).
  double flare_exit_height_m = 2.0;

  // --- Flare fallbacks (Flare -> FOLLOW) ------------------------------------------------
  /// Pad missed: horizontal error of the UAV centre beyond this [m]. 0.65 m: the pad's
  /// 0.85 m half-width minus the 0.18 m half-span of the feet (uav::UavParams), so a
  /// touchdown from there would put feet off the pad's short side. (Beyond
  /// over_pad_radius_m, when low, the min-altitude guard climbs at once instead.)
  double flare_miss_radius_m = 0.65;
  /// ... checked only below this height above the deck [m]; higher up the flare can still
  /// correct. Equal to flare_exit_height_m by default, i.e. everywhere in Flare.
  double flare_miss_height_m = 2.0;
  /// Pad lost: no visual measurement within this [s]. The flare starts at the landing
  /// profile's 0.8 m, where neither visual sensor can see the pad any more: the 1 m AprilTag
  /// fills the 42 deg vertical field of view of the D435 below 0.5 / tan(21 deg) = 1.3 m
  /// from the camera, and UVDAR's minimum range is 1 m (sensing/ defaults). The flare takes
  /// ~1.7 s at v_fa = 0.5 m/s plus the deck's heave, so a 1 s timeout declared the pad lost
  /// before touchdown (measured: every flare of a calm-sea run aborted). 2.5 s covers the
  /// flare; the predictor's 2 s horizon (and the range finder's deck returns) bridge it.
  double flare_measurement_timeout_s = 2.5;

  // --- Minimum-altitude guard ------------------------------------------------------------
  /// Below this world z the UAV climbs, in every airborne state except Get altitude (which
  /// already climbs to h_a) and Descent/Flare over the pad [m]. 3 m: above the crest of a
  /// Moderate sea (waves up to 2.5 m, Table 2) plus the USV's 1.3 m height (DESIGN.md §7).
  double min_altitude_m = 3.0;
  /// Climb ends at min_altitude_m + this [m]. 2 m: clear of the guard with margin.
  double climb_margin_m = 2.0;
  /// "Over the pad": horizontal distance to the pad centre below this [m]. 0.85 m: half
  /// the 1.7 m pad width (the inscribed circle of the pad rectangle).
  double over_pad_radius_m = 0.85;

  // --- Terminal cases --------------------------------------------------------------------
  /// More LANDING -> FOLLOW/Climb fallbacks than this ends in Aborted [-]. Each abort costs
  /// 10-20 s; the paper gives no limit; 10 keeps a failing run bounded.
  int max_aborted_landings = 10;
  /// Time since leaving Idle after which the mission is Aborted [s]. Disabled (infinity)
  /// by default: the scenario's time limit and the flight stack's battery failsafe own it.
  double mission_timeout_s = std::numeric_limits<double>::infinity();

  /// Throws std::invalid_argument naming the first bad field: non-finite or non-positive
  /// values, exit thresholds tighter than entry thresholds, and, with the landing profile,
  /// h_a not above the min altitude, h_t not above the flare exit height, the flare exit
  /// not above the flare height, and so on.
  void validate(const LandingProfile& profile) const;
};

}  // namespace deckland::mission
