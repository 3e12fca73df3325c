#include "deckland/sea/wave_field.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace deckland::sea {
namespace {

constexpr double kPi = std::numbers::pi;

WaveParams single_wave(double amplitude, double period, double steepness) {
  WaveParams p;
  p.components = 1;
  p.amplitude_m = amplitude;
  p.period_s = period;
  p.steepness = steepness;
  p.direction_rad = 0.7;
  p.phase_seed = 11;
  return p;
}

// q = 0, one component: zeta(p, t) = A cos(k d.p - w t + phi) with w^2 = g k, w = 2 pi / T.
TEST(WaveField, SingleWaveWithoutSteepnessIsPureCosine) {
  const WaveParams p = single_wave(0.7, 4.0, 0.0);
  const WaveField f(p);
  const double w = 2.0 * kPi / 4.0, k = w * w / 9.81;
  const WaveComponent& c = f.component(0);
  EXPECT_NEAR(c.omega_radps, w, 1e-12);
  EXPECT_NEAR(c.wavenumber_radpm, k, 1e-12);
  EXPECT_NEAR(c.direction.x(), std::cos(0.7), 1e-12);
  EXPECT_NEAR(c.direction.y(), std::sin(0.7), 1e-12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-80.0, 80.0), time(0.0, 100.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d xy(pos(rng), pos(rng));
    const double t = time(rng);
    const double theta =
        k * (std::cos(0.7) * xy.x() + std::sin(0.7) * xy.y()) - w * t + c.phase_rad;
    const SurfaceSample s = f.sample(xy, t);
    EXPECT_NEAR(s.elevation_m, 0.7 * std::cos(theta), 1e-12);
    EXPECT_EQ(s.newton_iterations, 0);
    EXPECT_TRUE(s.converged);
    // Slope closed form: grad zeta = -A k sin(theta) d.
    const Eigen::Vector3d n_expected =
        Eigen::Vector3d(0.7 * k * std::sin(theta) * std::cos(0.7),
                        0.7 * k * std::sin(theta) * std::sin(0.7), 1.0)
            .normalized();
    EXPECT_NEAR((s.normal_w - n_expected).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.velocity_w.z(), 0.7 * w * std::sin(theta), 1e-12);
    EXPECT_NEAR(s.velocity_w.head<2>().norm(), 0.0, 1e-15);
  }
}

// Full Gerstner (q_i = 1): the crest is sharper than the trough but the crest-to-trough
// height is still 2A, and the crest sits at zeta = +A.
TEST(WaveField, SingleTrochoidKeepsItsHeight) {
  const WaveField f(single_wave(0.5, 5.0, 1.0));
  EXPECT_NEAR(f.component(0).steepness, 1.0, 1e-15);  // q / (A k N) > 1 -> clamped
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 2000; ++k) {
    const double z = f.elevation(Eigen::Vector2d(3.0, -2.0), 5.0 * k / 2000.0);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  EXPECT_NEAR(hi, 0.5, 1e-4);
  EXPECT_NEAR(lo, -0.5, 1e-4);
}

WaveParams steep_field(double steepness) {
  WaveParams p;
  p.amplitude_m = 0.8;
  p.period_s = 4.0;
  p.steepness = steepness;
  p.direction_rad = -0.3;
  p.phase_seed = 5;
  return p;
}

// The displaced point of the solved x0 is the query, and its z is the returned elevation.
TEST(WaveField, TrochoidInversionIsConsistent) {
  for (const double q : {0.2, 0.6, 0.95}) {
    const WaveField f(steep_field(q));
    double sum_qak = 0.0;
    for (int i = 0; i < f.num_components(); ++i) {
      const WaveComponent& c = f.component(i);
      sum_qak += c.steepness * c.amplitude_m * c.wavenumber_radpm;
    }
    EXPECT_LE(sum_qak, q + 1e-12);
    EXPECT_GT(sum_qak, 0.5 * q);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> pos(-50.0, 50.0), time(0.0, 60.0);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector2d p(pos(rng), pos(rng));
      const double t = time(rng);
      const SurfaceSample s = f.sample(p, t);
      ASSERT_TRUE(s.converged) << "q " << q << " p " << p.transpose() << " t " << t;
      EXPECT_GT(s.newton_iterations, 0);
      // Recover x0 independently: a damped fixed-point iteration x0 = p + (x0 - x(x0)),
      // a contraction for q < 1, then compare.
      Eigen::Vector2d x0 = p;
      for (int it = 0; it < 2000; ++it) {
        const Eigen::Vector3d d = f.displaced_point(x0, t);
        x0 += p - d.head<2>();
      }
      const Eigen::Vector3d back = f.displaced_point(x0, t);
      EXPECT_NEAR((back.head<2>() - p).norm(), 0.0, 1e-9);
      EXPECT_NEAR(back.z(), s.elevation_m, 1e-9);
    }
  }
}

// Steepness changes the shape at a fixed point: with q > 0 zeta(p) differs from the q = 0
// field (which would be a wrong "inversion" that ignores the horizontal displacement).
TEST(WaveField, SteepnessChangesTheElevationAtAPoint) {
  const WaveField flat(steep_field(0.0)), steep(steep_field(0.9));
  double max_diff = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d p(0.37 * k, -0.11 * k);
    max_diff =
        std::max(max_diff, std::abs(flat.elevation(p, 0.1 * k) - steep.elevation(p, 0.1 * k)));
  }
  EXPECT_GT(max_diff, 0.05);
}

// Normal against central differences of the elevation: n ~ (-dzeta/dx, -dzeta/dy, 1).
TEST(WaveField, NormalMatchesNumericalGradient) {
  for (const double q : {0.0, 0.7}) {
    const WaveField f(steep_field(q));
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> pos(-40.0, 40.0), time(0.0, 30.0);
    const double h = 1e-5;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d p(pos(rng), pos(rng));
      const double t = time(rng);
      const double dzx =
          (f.elevation(p + Eigen::Vector2d(h, 0), t) - f.elevation(p - Eigen::Vector2d(h, 0), t)) /
          (2 * h);
      const double dzy =
          (f.elevation(p + Eigen::Vector2d(0, h), t) - f.elevation(p - Eigen::Vector2d(0, h), t)) /
          (2 * h);
      const Eigen::Vector3d n_num = Eigen::Vector3d(-dzx, -dzy, 1.0).normalized();
      const SurfaceSample s = f.sample(p, t);
      EXPECT_NEAR(s.normal_w.norm(), 1.0, 1e-12);
      EXPECT_NEAR((s.normal_w - n_num).norm(), 0.0, 1e-6) << "q " << q;
    }
  }
}

// Velocity against a central difference in time of the displaced point of the solved x0.
TEST(WaveField, VelocityMatchesNumericalTimeDerivative) {
  for (const double ramp : {0.0, 30.0}) {
    WaveParams p = steep_field(0.7);
    p.ramp_s = ramp;
    const WaveField f(p);
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> pos(-40.0, 40.0), time(1.0, 29.0);
    const double h = 1e-5;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d xy(pos(rng), pos(rng));
      const double t = time(rng);
      const SurfaceSample s = f.sample(xy, t);
      // x0 from the returned sample: invert via the fixed point as above.
      Eigen::Vector2d x0 = xy;
      for (int it = 0; it < 2000; ++it) x0 += xy - f.displaced_point(x0, t).head<2>();
      const Eigen::Vector3d v_num =
          (f.displaced_point(x0, t + h) - f.displaced_point(x0, t - h)) / (2 * h);
      EXPECT_NEAR((s.velocity_w - v_num).norm(), 0.0, 1e-6) << "ramp " << ramp;
    }
  }
}

TEST(WaveField, PhasesAreDeterministicPerSeed) {
  WaveParams p = steep_field(0.5);
  const WaveField a(p), b(p);
  p.phase_seed = 6;
  const WaveField c(p);
  bool any_differs = false;
  for (int i = 0; i < a.num_components(); ++i) {
    EXPECT_EQ(a.component(i).phase_rad, b.component(i).phase_rad);
    EXPECT_GE(a.component(i).phase_rad, 0.0);
    EXPECT_LT(a.component(i).phase_rad, 2 * kPi);
    any_differs = any_differs || a.component(i).phase_rad != c.component(i).phase_rad;
  }
  EXPECT_TRUE(any_differs);
  const Eigen::Vector2d q(4.0, 2.0);
  EXPECT_EQ(a.elevation(q, 12.3), b.elevation(q, 12.3));
  EXPECT_NE(a.elevation(q, 12.3), c.elevation(q, 12.3));
}

// CWR: a_i = A s^n, k_i = k_p / s^n, directions rotated by n * angle, n = -1, 0, 1.
TEST(WaveField, CwrComponentsFollowVrxParameterisation) {
  WaveParams p;
  p.amplitude_m = 0.5;
  p.period_s = 5.0;
  p.scale = 1.5;
  p.angle_rad = 0.4;
  p.direction_rad = 0.2;
  p.steepness = 0.1;
  const WaveField f(p);
  const double kp = std::pow(2 * kPi / 5.0, 2) / 9.81;
  for (int i = 0; i < 3; ++i) {
    const int n = i - 1;
    const WaveComponent& c = f.component(i);
    EXPECT_NEAR(c.amplitude_m, 0.5 * std::pow(1.5, n), 1e-12);
    EXPECT_NEAR(c.wavenumber_radpm, kp / std::pow(1.5, n), 1e-12);
    EXPECT_NEAR(c.omega_radps * c.omega_radps, 9.81 * c.wavenumber_radpm, 1e-12);
    EXPECT_NEAR(std::atan2(c.direction.y(), c.direction.x()), 0.2 + 0.4 * n, 1e-12);
    EXPECT_NEAR(c.steepness, 0.1 / (c.amplitude_m * c.wavenumber_radpm * 3), 1e-12);
  }
}

// PMS: the component amplitudes follow sqrt(2 S_PM(w) dw); with gain 0 the peak one is A.
TEST(WaveField, PmsSamplesPiersonMoskowitz) {
  WaveParams p;
  p.model = SpectrumModel::kPms;
  p.amplitude_m = 0.4;
  p.period_s = 6.0;
  p.scale = 1.5;
  const WaveField derived(p);
  EXPECT_NEAR(derived.component(1).amplitude_m, 0.4, 1e-12);
  EXPECT_NEAR(derived.component(1).omega_radps, 2 * kPi / 6.0, 1e-12);
  p.gain = 1.0;
  const WaveField unit(p);
  const double wp = 2 * kPi / 6.0, g = 9.81;
  const double w[3] = {wp / 1.5, wp, wp * 1.5};
  const double dw[3] = {wp * (1 - 1 / 1.5), wp * (1.5 - 1 / 1.5) / 2, wp * (1.5 - 1)};
  for (int i = 0; i < 3; ++i) {
    const double S = 0.0081 * g * g / std::pow(w[i], 5) * std::exp(-1.25 * std::pow(wp / w[i], 4));
    EXPECT_NEAR(unit.component(i).amplitude_m, std::sqrt(2 * S * dw[i]), 1e-12);
    EXPECT_NEAR(unit.component(i).wavenumber_radpm, w[i] * w[i] / g, 1e-12);
    EXPECT_NEAR(derived.component(i).amplitude_m / unit.component(i).amplitude_m,
                derived.component(1).amplitude_m / unit.component(1).amplitude_m, 1e-12);
  }
}

TEST(WaveField, RampStartCanBeBeforeZero) {
  // The World ramps the sea from the start of the boat's history (t = -60 s).
  WaveParams p = steep_field(0.5);
  p.ramp_s = 20.0;
  p.ramp_start_s = -60.0;
  const WaveField early(p);
  const Eigen::Vector2d q(3.0, -1.0);
  EXPECT_EQ(early.ramp(-61.0), 0.0);
  EXPECT_NEAR(early.ramp(-50.0), 0.5, 1e-12);
  EXPECT_EQ(early.ramp(-40.0), 1.0);
  EXPECT_EQ(early.ramp(0.0), 1.0);
  EXPECT_EQ(early.sample(q, -65.0).elevation_m, 0.0);
  // After its ramp the field is the unramped one.
  p.ramp_s = 0.0;
  p.ramp_start_s = 0.0;
  const WaveField full(p);
  EXPECT_EQ(early.elevation(q, -30.0), full.elevation(q, -30.0));
  // The vertical velocity carries the ramp's rate, shifted with it (q = 0: the surface
  // point does not move horizontally, so vz is the elevation's rate at a fixed point).
  WaveParams lin = steep_field(0.0);
  lin.ramp_s = 20.0;
  lin.ramp_start_s = -60.0;
  const WaveField early_lin(lin);
  const double h = 1e-5;
  const double vz_num =
      (early_lin.elevation(q, -50.0 + h) - early_lin.elevation(q, -50.0 - h)) / (2 * h);
  EXPECT_NEAR(early_lin.sample(q, -50.0).velocity_w.z(), vz_num, 1e-5);
  p.ramp_s = 20.0;
  p.ramp_start_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(WaveField{p}, std::invalid_argument);
}

TEST(WaveField, RampStartsStillAndIsSmooth) {
  WaveParams p = steep_field(0.5);
  p.ramp_s = 20.0;
  const WaveField ramped(p);
  p.ramp_s = 0.0;
  const WaveField full(p);
  const Eigen::Vector2d q(1.0, 2.0);
  EXPECT_EQ(ramped.ramp(-1.0), 0.0);
  EXPECT_EQ(ramped.ramp(0.0), 0.0);
  EXPECT_EQ(ramped.ramp(20.0), 1.0);
  EXPECT_NEAR(ramped.ramp(10.0), 0.5, 1e-12);
  EXPECT_EQ(full.ramp(-5.0), 1.0);
  const SurfaceSample s0 = ramped.sample(q, -3.0);
  EXPECT_EQ(s0.elevation_m, 0.0);
  EXPECT_EQ(s0.velocity_w, Eigen::Vector3d::Zero());
  EXPECT_EQ(ramped.elevation(q, 25.0), full.elevation(q, 25.0));
  // Monotone, C1 at both ends (slope ~0 near 0 and ramp_s).
  double prev = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double r = ramped.ramp(0.1 * k);
    EXPECT_GE(r, prev);
    prev = r;
  }
  EXPECT_LT(ramped.ramp(0.2), 1e-3);
  EXPECT_GT(ramped.ramp(19.8), 1.0 - 1e-3);
  // Halfway through the ramp the vertical extent is half (q = 0 keeps zeta linear in r).
  WaveParams lin = steep_field(0.0);
  lin.ramp_s = 20.0;
  const WaveField lin_ramped(lin);
  lin.ramp_s = 0.0;
  const WaveField lin_full(lin);
  EXPECT_NEAR(lin_ramped.elevation(q, 10.0), 0.5 * lin_full.elevation(q, 10.0), 1e-12);
}

TEST(WaveField, CalmSeaIsFlat) {
  const WaveField f = WaveField::calm();
  const SurfaceSample s = f.sample(Eigen::Vector2d(10.0, -3.0), 42.0);
  EXPECT_EQ(s.elevation_m, 0.0);
  EXPECT_EQ(s.normal_w, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(s.velocity_w, Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.converged);
}

TEST(WaveField, NonFiniteQueryGivesStillWaterAndFlag) {
  const WaveField f(steep_field(0.5));
  const SurfaceSample s = f.sample(Eigen::Vector2d(std::nan(""), 0.0), 1.0);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.elevation_m, 0.0);
  EXPECT_FALSE(
      f.sample(Eigen::Vector2d(1.0, 0.0), std::numeric_limits<double>::infinity()).converged);
}

// A pontoon's points: sample_line() is sample() at each point, to rounding without steepness
// (the phases rotate along the line) and exactly with it (each point is solved).
TEST(WaveField, LineSamplesAreThePointSamples) {
  for (const double q : {0.0, 0.5}) {
    WaveParams p = steep_field(q);
    p.ramp_s = 20.0;  // mid-ramp: the ramp's rate enters the velocity
    const WaveField f(p);
    const Eigen::Vector2d p0(31.0, -12.5), step(0.21, -0.09);
    std::array<SurfaceSample, 40> line;
    const double t = 7.3;
    f.sample_line(p0, step, t, line);
    for (std::size_t k = 0; k < line.size(); ++k) {
      const SurfaceSample s = f.sample(p0 + static_cast<double>(k) * step, t);
      if (q == 0.0) {
        EXPECT_NEAR(line[k].elevation_m, s.elevation_m, 1e-13) << "k = " << k;
        EXPECT_LT((line[k].normal_w - s.normal_w).norm(), 1e-13) << "k = " << k;
        EXPECT_LT((line[k].velocity_w - s.velocity_w).norm(), 1e-13) << "k = " << k;
      } else {
        EXPECT_EQ(line[k].elevation_m, s.elevation_m) << "k = " << k;
        EXPECT_EQ(line[k].normal_w, s.normal_w) << "k = " << k;
        EXPECT_EQ(line[k].newton_iterations, s.newton_iterations);
      }
    }
    EXPECT_GT(std::abs(line[5].elevation_m - line[30].elevation_m), 1e-3);  // not flat
  }
  std::array<SurfaceSample, 3> bad;
  WaveField(steep_field(0.0))
      .sample_line(Eigen::Vector2d(std::nan(""), 0.0), Eigen::Vector2d(1.0, 0.0), 1.0, bad);
  for (const SurfaceSample& s : bad) EXPECT_FALSE(s.converged);
}

TEST(WaveField, InvalidParamsThrow) {
  const auto bad = [](auto mutate) {
    WaveParams p;
    mutate(p);
    EXPECT_THROW(WaveField{p}, std::invalid_argument);
  };
  bad([](WaveParams& p) { p.period_s = 0.0; });
  bad([](WaveParams& p) { p.period_s = std::nan(""); });
  bad([](WaveParams& p) { p.amplitude_m = -0.1; });
  bad([](WaveParams& p) { p.components = 0; });
  bad([](WaveParams& p) { p.components = kMaxWaveComponents + 1; });
  bad([](WaveParams& p) { p.steepness = 1.2; });
  bad([](WaveParams& p) { p.steepness = -0.1; });
  bad([](WaveParams& p) { p.scale = 0.0; });
  bad([](WaveParams& p) { p.gravity_mps2 = 0.0; });
  bad([](WaveParams& p) { p.ramp_s = -1.0; });
  bad([](WaveParams& p) { p.gain = -1.0; });
  bad([](WaveParams& p) { p.angle_rad = std::numeric_limits<double>::infinity(); });
  bad([](WaveParams& p) {
    p.model = SpectrumModel::kPms;
    p.scale = 1.0;
  });
  bad([](WaveParams& p) {
    p.model = SpectrumModel::kPms;
    p.components = 1;
  });
  EXPECT_NO_THROW(WaveField{WaveParams{}});
}

}  // namespace
}  // namespace deckland::sea
