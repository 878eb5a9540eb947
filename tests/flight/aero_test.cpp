#include "formsim/flight/aero.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(GroundEffectTest, FactorInClosedForm) {
  // 1 / (1 - (R / 4z)^2) at z = R, 2R, 4R and R / 2 (by hand: 16/15, 64/63, 256/255, 4/3).
  for (double R : {0.1, 0.127, 1.0}) {
    EXPECT_NEAR(GroundEffectThrustFactor(R, R), 16.0 / 15.0, 1e-15) << "R " << R;
    EXPECT_NEAR(GroundEffectThrustFactor(2.0 * R, R), 64.0 / 63.0, 1e-15) << "R " << R;
    EXPECT_NEAR(GroundEffectThrustFactor(4.0 * R, R), 256.0 / 255.0, 1e-15) << "R " << R;
    EXPECT_NEAR(GroundEffectThrustFactor(0.5 * R, R), 4.0 / 3.0, 1e-15) << "R " << R;
    // Far above, the geometric series 1 + q^2 + q^4 + ..., q = R / 4z = 1 / 4000.
    EXPECT_NEAR(GroundEffectThrustFactor(1000.0 * R, R), 1.0 + 1.0 / 16e6 + 1.0 / 256e12, 1e-15);
  }
}

TEST(GroundEffectTest, ClampedBelowHalfARadius) {
  const double R = 0.12;
  // At and below z = R / 2 (through the pole at R / 4, the ground and below) the factor is 4/3.
  for (double z : {0.5 * R, 0.4 * R, 0.25 * R, 0.1 * R, 0.0, -1.0}) {
    EXPECT_DOUBLE_EQ(GroundEffectThrustFactor(z, R), 4.0 / 3.0) << "z " << z;
  }
  // Continuous at the clamp and decreasing above it.
  EXPECT_NEAR(GroundEffectThrustFactor(0.5 * R * (1.0 + 1e-9), R), 4.0 / 3.0, 1e-8);
  double previous = GroundEffectThrustFactor(0.5 * R, R);
  for (double z = 0.51 * R; z < 20.0 * R; z += 0.01 * R) {
    const double f = GroundEffectThrustFactor(z, R);
    EXPECT_LT(f, previous) << "z " << z;
    EXPECT_GT(f, 1.0) << "z " << z;
    previous = f;
  }
}

TEST(GroundEffectTest, HoverThrustAtAHeight) {
  const double m = 1.5, g = 9.81, R = 0.12;
  const double W = m * g;
  for (double z : {0.06, 0.1, 0.2, 0.5, 1.0, 4.0}) {
    const double t_inf = HoverThrustOutOfGroundEffect(W, z, R);
    EXPECT_NEAR(t_inf * GroundEffectThrustFactor(z, R), W, 1e-12) << "z " << z;
    const double q = R / (4.0 * z);
    EXPECT_NEAR(t_inf, W * (1.0 - q * q), 1e-12) << "z " << z;
  }
  // Below the clamp the rotors need 3/4 of the weight.
  EXPECT_NEAR(HoverThrustOutOfGroundEffect(W, 0.0, R), 0.75 * W, 1e-12);
  // At z = R: 15/16 of the weight.
  EXPECT_NEAR(HoverThrustOutOfGroundEffect(W, R, R), W * 15.0 / 16.0, 1e-12);
}

TEST(GroundEffectTest, RejectsBadInputs) {
  EXPECT_THROW(GroundEffectThrustFactor(std::nan(""), 0.1), std::invalid_argument);
  EXPECT_THROW(GroundEffectThrustFactor(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(GroundEffectThrustFactor(1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(HoverThrustOutOfGroundEffect(INFINITY, 1.0, 0.1), std::invalid_argument);
}

// A 1.5 kg quadrotor in hover: T = 14.715 N over four rotors of R = 0.12 m.
RotorWakeParams Quad() {
  RotorWakeParams w;
  w.thrust_n = 1.5 * 9.81;
  w.disk_area_m2 = 4.0 * kPi * 0.12 * 0.12;
  return w;
}

TEST(DownwashTest, InducedVelocityOfMomentumTheory) {
  const RotorWakeParams w = Quad();
  // v_h = sqrt(T / (2 rho A)) = sqrt(14.715 / (2 x 1.225 x 0.180956)) = 5.761173 m/s (python3).
  EXPECT_NEAR(HoverInducedVelocityMps(w), 5.761173, 1e-6);
}

TEST(DownwashTest, VanishesAtAndAboveTheDisk) {
  const RotorWakeParams w = Quad();
  for (double d : {0.0, -0.01, -1.0, -100.0}) {
    for (double r : {0.0, 0.1, 2.0}) {
      EXPECT_EQ(DownwashVelocityMps(w, d, r), 0.0) << "d " << d << " r " << r;
      EXPECT_EQ(DownwashOn(w, 0.05, d, r).force_n, 0.0);
    }
  }
}

TEST(DownwashTest, OnTheAxisInClosedForm) {
  const RotorWakeParams w = Quad();
  const double v_h = std::sqrt(w.thrust_n / (2.0 * w.air_density_kgpm3 * w.disk_area_m2));
  // Just below the disk the axis carries the induced velocity.
  EXPECT_NEAR(DownwashVelocityMps(w, 1e-12, 0.0), v_h, 1e-9);
  const double b0 = 2.0 * std::sqrt(w.disk_area_m2 / kPi);  // 2 x sqrt(4) x 0.12 = 0.48 m
  EXPECT_NEAR(b0, 0.48, 1e-15);
  for (double d : {0.1, 0.5, 1.0, 3.0, 10.0}) {
    // w_c(d) = v_h b0 / (b0 + S d): the same momentum flux spread over a wider jet.
    EXPECT_NEAR(DownwashVelocityMps(w, d, 0.0), v_h * b0 / (b0 + w.spreading_rate * d), 1e-12)
        << "d " << d;
  }
  // Far below, Pope's 1/d decay: d w_c(d) -> K / S, K = sqrt(2 T / (pi rho)), with the next
  // term of the expansion, -(K / S) b0 / (S d), as the tolerance's scale.
  const double far = 1e6;
  const double k_over_s =
      std::sqrt(2.0 * w.thrust_n / (kPi * w.air_density_kgpm3)) / w.spreading_rate;
  const double next_term = k_over_s * b0 / (w.spreading_rate * far);
  EXPECT_NEAR(far * DownwashVelocityMps(w, far, 0.0), k_over_s - next_term, 1e-2 * next_term);
}

TEST(DownwashTest, DecaysWithDistanceAndLateralOffset) {
  // At a lateral offset r the wake arrives as it spreads: d/db of -ln b - r^2 / b^2 is zero at
  // b = sqrt(2) r, so w(d, r) grows with d until b(d) = sqrt(2) r and decays after. Within
  // r <= b0 / sqrt(2) (0.339 m here), it decays from the disk down.
  const RotorWakeParams w = Quad();
  const double b0 = 0.48;
  for (double r : {0.0, 0.2, 0.33, 0.6, 1.5}) {
    const double d_peak = std::max(0.0, (std::sqrt(2.0) * r - b0) / w.spreading_rate);
    double previous = DownwashVelocityMps(w, 1e-9, r);
    for (double d = 0.05; d < 40.0; d += 0.05) {
      const double v = DownwashVelocityMps(w, d, r);
      if (d > d_peak + 0.05) {
        EXPECT_LT(v, previous) << "d " << d << " r " << r;
      } else if (d < d_peak - 0.05) {
        EXPECT_GT(v, previous) << "d " << d << " r " << r;
      }
      previous = v;
    }
  }
  for (double d : {0.3, 1.0, 5.0}) {
    double previous = DownwashVelocityMps(w, d, 0.0);
    for (double r = 0.05; r < 5.0; r += 0.05) {
      const double v = DownwashVelocityMps(w, d, r);
      EXPECT_LT(v, previous) << "d " << d << " r " << r;
      EXPECT_EQ(v, DownwashVelocityMps(w, d, -r));  // symmetric about the axis
      previous = v;
    }
    // The Gaussian profile: at r = b(d) the velocity is 1/e of the axis's.
    const double b = 0.48 + w.spreading_rate * d;
    EXPECT_NEAR(DownwashVelocityMps(w, d, b) / DownwashVelocityMps(w, d, 0.0), std::exp(-1.0),
                1e-14);
  }
}

TEST(DownwashTest, CarriesTheThrustAsMomentumFlux) {
  // rho integral_0^inf w(d, r)^2 2 pi r dr = T at every depth: the midpoint rule on [0, 8 b],
  // beyond which the Gaussian's square leaves less than exp(-128) of it.
  const RotorWakeParams w = Quad();
  for (double d : {1e-9, 0.2, 1.0, 10.0}) {
    const double b = 0.48 + w.spreading_rate * d;
    const int n = 20000;
    const double h = 8.0 * b / n;
    double flux = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * h;
      const double v = DownwashVelocityMps(w, d, r);
      flux += w.air_density_kgpm3 * v * v * 2.0 * kPi * r * h;
    }
    EXPECT_NEAR(flux, w.thrust_n, 1e-6 * w.thrust_n) << "d " << d;
  }
}

TEST(DownwashTest, ForceIsQuadraticDragOfTheWake) {
  const RotorWakeParams w = Quad();
  const double cda = 0.04;
  for (double d : {0.3, 1.0, 4.0}) {
    const Downwash dw = DownwashOn(w, cda, d, 0.1);
    EXPECT_EQ(dw.velocity_mps, DownwashVelocityMps(w, d, 0.1));
    EXPECT_NEAR(dw.force_n, 0.5 * 1.225 * cda * dw.velocity_mps * dw.velocity_mps, 1e-15);
    EXPECT_GT(dw.force_n, 0.0);
  }
  // No thrust, no wake.
  RotorWakeParams idle = w;
  idle.thrust_n = 0.0;
  EXPECT_EQ(DownwashOn(idle, cda, 1.0, 0.0).force_n, 0.0);
}

TEST(DownwashTest, ValidateNamesTheParameter) {
  const auto message = [](const RotorWakeParams& w) {
    try {
      w.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  RotorWakeParams w = Quad();
  EXPECT_EQ(message(w), "no error");
  w.thrust_n = -1.0;
  EXPECT_NE(message(w).find("wake.thrust_n"), std::string::npos) << message(w);
  w = Quad();
  w.disk_area_m2 = 0.0;
  EXPECT_NE(message(w).find("wake.disk_area_m2"), std::string::npos) << message(w);
  w = Quad();
  w.air_density_kgpm3 = std::nan("");
  EXPECT_NE(message(w).find("wake.air_density_kgpm3"), std::string::npos) << message(w);
  w = Quad();
  w.spreading_rate = 0.0;
  EXPECT_NE(message(w).find("wake.spreading_rate"), std::string::npos) << message(w);
  EXPECT_THROW(DownwashOn(Quad(), -0.1, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(DownwashVelocityMps(Quad(), std::nan(""), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace formsim
