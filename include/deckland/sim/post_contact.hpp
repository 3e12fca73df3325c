#pragma once
/// @file
/// A landing judged to its end (issue 14). The touchdown metrics are taken at the first deck
/// contact (DESIGN.md §10, run_result.hpp), but on a deck that heaves at 2 m/s what goes wrong
/// often goes wrong after it: the UAV bounces off, tips over, slides off the pad, or reaches
/// the hull or the water. From the first deck contact on, the world hands this judge one
/// ground-truth sample per physics step until the landing has settled:
///   all four feet on the pad, the motors at idle (disarmed and spun down below omega_min),
///   the UAV centre over the pad and no longer sliding (within 2 cm), held for settle_hold_s.
/// A landing that neither settles nor fails before the run's after-contact limit is
/// "not settled": a UAV still pressing on a deck with its motors on has not landed.
///
/// Criteria (each a ground-truth test on every sample; the first failure in time is the
/// post-contact outcome):
///  - bounced:     the lowest foot is more than max_bounce_m above the deck plane (along its
///                 normal): all four feet have left the deck (the 5 cm);
///  - tipped over: the angle between the body z axis and the deck normal exceeds the static
///                 tip-over angle atan(foot_half_span / landing_gear_height) (50.2 deg for the
///                 T650 of uav_params.hpp): beyond it the weight no longer rights the UAV;
///  - slid off:    the UAV centre, projected on the pad plane, leaves the pad rectangle;
///  - hull / water contact later: HullBox::touched, or a foot on the water.
/// Bounced and slid off do not end the judgement (the record keeps the largest bounce and
/// slide); tipped over, hull and water contact do.
///
/// Nothing here allocates; add() never throws.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>

namespace deckland::sim {

/// Thresholds of the judgement (the scenario's `success` block).
struct PostContactParams {
  double max_bounce_m = 0.05;  ///< issue 14: "the feet leave the deck by more than 5 cm" [m]
  double settle_hold_s = 2.0;  ///< issue 14: settled "for 2 s" [s]
  /// The static tip-over angle [deg]: atan(foot_half_span / landing_gear_height) of the UAV
  /// (tip_over_angle_deg()); the world sets it from the scenario's UAV.
  double tip_over_deg = 50.19;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// atan(foot_half_span / landing_gear_height) in degrees: the tilt against the deck at which
/// the CoG passes over the line through two feet (the square foot pattern, tipping about a
/// side) [deg].
double tip_over_angle_deg(double foot_half_span_m, double landing_gear_height_m);

/// What happened after the first deck contact (bit flags of PostContactRecord::events).
enum PostContactEvent : std::uint8_t {
  kPostBounced = 1u << 0,
  kPostTippedOver = 1u << 1,
  kPostSlidOff = 1u << 2,
  kPostHullContact = 1u << 3,
  kPostWaterContact = 1u << 4,
};

/// One ground-truth sample after the first deck contact.
struct PostContactSample {
  double t_s = 0.0;
  /// Height of the lowest foot above the deck plane, along the deck normal (negative when the
  /// feet press into it) [m].
  double lowest_foot_clearance_m = 0.0;
  int feet_on_pad = 0;  ///< feet in contact with the deck (inside the pad rectangle)
  /// The UAV centre in the pad frame, projected on the pad plane [m].
  Eigen::Vector2d centre_p = Eigen::Vector2d::Zero();
  bool centre_over_pad = true;  ///< centre_p inside the pad rectangle
  double tilt_deg = 0.0;        ///< angle between the body z axis and the deck normal [deg]
  bool motors_idle = false;     ///< disarmed and every rotor below omega_min
  bool hull_contact = false;    ///< HullBox::touched now (when the scenario forbids it)
  bool water_contact = false;   ///< a foot on the water now (when the scenario forbids it)
};

/// run.json "post_contact".
struct PostContactRecord {
  bool judged = false;        ///< a first deck contact happened and the judge ran
  double max_bounce_m = 0.0;  ///< largest lowest-foot clearance above the deck [m]
  double max_tilt_deg = 0.0;  ///< largest tilt of the body z axis against the deck normal [deg]
  /// Largest distance of the centre, in the pad plane, from where it was at the first contact [m].
  double slide_m = 0.0;
  bool settled = false;
  /// From the first contact to the start of the held settled window (NaN if not settled) [s].
  double settle_time_s = std::numeric_limits<double>::quiet_NaN();
  std::uint8_t events = 0;  ///< PostContactEvent flags
  /// The first event in time (0: none), and when [s].
  std::uint8_t first_event = 0;
  double first_event_time_s = std::numeric_limits<double>::quiet_NaN();
};

/// The sample of a UAV body against a deck plane (the pad rectangle: deck.half_length_m,
/// deck.half_width_m): what the world and the tests hand to the judge. feet_w are the feet in
/// W, feet their contact state of the last step; armed the motor command's arming; hull and
/// water the contacts the scenario forbids, as found now.
struct UavBodyState;
struct ContactReport;
struct DeckPlane;
PostContactSample make_post_contact_sample(double t_s, const UavBodyState& body,
                                           const std::array<Eigen::Vector3d, 4>& feet_w,
                                           const ContactReport& contact, const DeckPlane& deck,
                                           bool armed, double omega_min_radps, bool hull,
                                           bool water);

class PostContactJudge {
 public:
  /// @throws std::invalid_argument for invalid params.
  explicit PostContactJudge(const PostContactParams& params = {});

  /// The first deck contact: starts the judgement with its sample.
  void start(const PostContactSample& first);
  /// One later sample. Returns true once the judgement is complete: settled, tipped over, or a
  /// hull or water contact (the world then ends the run).
  bool add(const PostContactSample& s);

  bool started() const { return record_.judged; }
  bool complete() const { return complete_; }
  const PostContactRecord& record() const { return record_; }
  const PostContactParams& params() const { return params_; }

 private:
  void mark(std::uint8_t event, double t_s);

  PostContactParams params_;
  PostContactRecord record_{};
  double t_first_s_ = 0.0;
  Eigen::Vector2d centre0_p_ = Eigen::Vector2d::Zero();
  double t_settle_start_s_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d settle_centre_p_ = Eigen::Vector2d::Zero();
  /// The centre may creep this far within the settled window (the skids' elastic give and
  /// the deck's rocking under a resting UAV are millimetres) [m].
  static constexpr double kSettleDrift_m = 0.02;
  bool complete_ = false;
};

}  // namespace deckland::sim
