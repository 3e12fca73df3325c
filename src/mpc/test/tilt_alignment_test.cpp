#include "deckland/mpc/tilt_alignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace deckland::mpc {
namespace {
namespace idx = math::idx;
constexpr double kG = 9.81;
constexpr double kDeg = std::numbers::pi / 180.0;

/// A pad moving at a constant velocity with a constant tilt, and a guide that falls
/// 0.05 m per stage from `h0`.
struct Case {
  std::array<math::Vector12, kHorizon> ref{};
  std::array<double, kHorizon> feet{};
};
Case make_case(double h0) {
  Case c;
  for (int k = 0; k < kHorizon; ++k) {
    const double t = (k + 1) * kStepS;
    math::Vector12& r = c.ref[static_cast<std::size_t>(k)];
    r.setZero();
    r(idx::kX) = 3.0 + 1.0 * t;
    r(idx::kY) = -2.0 + 0.5 * t;
    r(idx::kZ) = 1.0;
    r(idx::kRoll) = 5.0 * kDeg;
    r(idx::kPitch) = -3.0 * kDeg;
    r(idx::kYaw) = 0.7;
    r(idx::kVx) = 1.0;
    r(idx::kVy) = 0.5;
    c.feet[static_cast<std::size_t>(k)] = h0 - 0.05 * (k + 1);
  }
  return c;
}

/// Horizontal acceleration of the hover linearisation at a reference's tilt (eq. 13-14).
Eigen::Vector2d tilt_accel(const math::Vector12& r) {
  const double c = std::cos(r(idx::kYaw)), s = std::sin(r(idx::kYaw));
  return kG * Eigen::Vector2d(c * r(idx::kPitch) + s * r(idx::kRoll),
                              s * r(idx::kPitch) - c * r(idx::kRoll));
}

/// Flies a point mass from the first reference stage with the acceleration of the
/// reference's tilt (linear between stages, integrated finely) to stage k_td and returns
/// its distance from the pad there.
double drift_at_touchdown(const Case& c, int k_td,
                          const std::array<math::Vector12, kHorizon>& pad) {
  Eigen::Vector2d p = c.ref[0].segment<2>(idx::kX), v = c.ref[0].segment<2>(idx::kVx);
  const int sub = 1000;
  const double h = kStepS / sub;
  for (int k = 0; k < k_td; ++k) {
    const Eigen::Vector2d a0 = tilt_accel(c.ref[static_cast<std::size_t>(k)]);
    const Eigen::Vector2d a1 = tilt_accel(c.ref[static_cast<std::size_t>(k + 1)]);
    for (int s = 0; s < sub; ++s) {
      const Eigen::Vector2d a = a0 + (a1 - a0) * ((s + 0.5) / sub);
      p += v * h + 0.5 * a * h * h;
      v += a * h;
    }
  }
  return (p - pad[static_cast<std::size_t>(k_td)].segment<2>(idx::kX)).norm();
}

TEST(TiltAlignment, ShareIsASmoothstepInTimeToTouchdown) {
  EXPECT_DOUBLE_EQ(tilt_alignment_share(0.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(tilt_alignment_share(-0.1, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(tilt_alignment_share(0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(tilt_alignment_share(2.0, 0.5), 0.0);
  EXPECT_NEAR(tilt_alignment_share(0.25, 0.5), 0.5, 1e-12);
  EXPECT_GT(tilt_alignment_share(0.1, 0.5), tilt_alignment_share(0.2, 0.5));
}

TEST(TiltAlignment, TouchdownBeyondTheHorizonLeavesTheReference) {
  Case c = make_case(1.5);  // the guide is still 0.5 m up at the last stage
  const auto before = c.ref;
  EXPECT_FALSE(align_reference_with_tilt(c.ref, c.feet, 0.5, kG));
  for (int k = 0; k < kHorizon; ++k) {
    EXPECT_EQ(c.ref[static_cast<std::size_t>(k)], before[static_cast<std::size_t>(k)]);
  }
  Case d = make_case(0.5);
  EXPECT_FALSE(align_reference_with_tilt(d.ref, d.feet, 0.0, kG));
}

TEST(TiltAlignment, TheTiltedReferenceArrivesOnThePadWithTheDecksAttitude) {
  Case c = make_case(0.75);  // feet 0 at stage 14 (t = 1.5 s)
  const int k_td = 14;
  const auto pad = c.ref;
  // The paper's reference (pad position, deck tilt from the start) drifts decimetres.
  EXPECT_GT(drift_at_touchdown(c, k_td, pad), 0.5);
  ASSERT_TRUE(align_reference_with_tilt(c.ref, c.feet, 0.5, kG));
  // The aligned one is flyable: its own tilt carries it from its first stage onto the pad.
  EXPECT_LT(drift_at_touchdown(c, k_td, pad), 0.01);
  for (int k = 0; k < kHorizon; ++k) {
    const math::Vector12& r = c.ref[static_cast<std::size_t>(k)];
    const math::Vector12& p = pad[static_cast<std::size_t>(k)];
    EXPECT_EQ(r(idx::kZ), p(idx::kZ));
    EXPECT_EQ(r(idx::kYaw), p(idx::kYaw));
    EXPECT_EQ(r(idx::kVz), p(idx::kVz));
    if (k >= k_td) {  // from touchdown on: the pad itself, with the deck's attitude
      EXPECT_NEAR((r - p).norm(), 0.0, 1e-12) << "stage " << k;
    } else if (k < k_td - 5) {  // before the alignment: level (the pad does not accelerate)
      EXPECT_NEAR(r(idx::kRoll), 0.0, 1e-12);
      EXPECT_NEAR(r(idx::kPitch), 0.0, 1e-12);
    }
  }
  // At the start of the alignment the UAV is offset by the drift of 0.5 s of tilt
  // (centimetres); before it the offset only changes at the constant relative velocity
  // that the alignment will cancel.
  const auto offset = [&](int k) {
    return Eigen::Vector2d((c.ref[static_cast<std::size_t>(k)] - pad[static_cast<std::size_t>(k)])
                               .segment<2>(idx::kX));
  };
  const auto offset_rate = [&](int k) {
    return Eigen::Vector2d((c.ref[static_cast<std::size_t>(k)] - pad[static_cast<std::size_t>(k)])
                               .segment<2>(idx::kVx));
  };
  EXPECT_GT(offset(k_td - 5).norm(), 0.02);
  EXPECT_LT(offset(k_td - 5).norm(), 0.2);
  EXPECT_NEAR((offset_rate(0) - offset_rate(k_td - 6)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((offset(0) - offset(k_td - 6) + (k_td - 6) * kStepS * offset_rate(0)).norm(), 0.0,
              1e-9);
}

TEST(TiltAlignment, FollowsAnAcceleratingPadBeforeTheAlignment) {
  Case c = make_case(0.75);
  for (int k = 0; k < kHorizon; ++k) {  // level pad accelerating at 0.5 m/s^2 along x
    math::Vector12& r = c.ref[static_cast<std::size_t>(k)];
    const double t = (k + 1) * kStepS;
    r(idx::kRoll) = r(idx::kPitch) = 0.0;
    r(idx::kYaw) = 0.0;
    r(idx::kX) = 0.25 * t * t;
    r(idx::kVx) = 0.5 * t;
  }
  ASSERT_TRUE(align_reference_with_tilt(c.ref, c.feet, 0.5, kG));
  // Far from touchdown the attitude reference is the pitch that gives the pad's 0.5 m/s^2.
  EXPECT_NEAR(c.ref[2](idx::kPitch), 0.5 / kG, 1e-9);
  EXPECT_NEAR(c.ref[2](idx::kRoll), 0.0, 1e-12);
  // At touchdown it is the (level) deck's.
  EXPECT_NEAR(c.ref[14](idx::kPitch), 0.0, 1e-12);
}

}  // namespace
}  // namespace deckland::mpc
