// Acap, the cap model's closed form, against direct numerical integration of the
// cosine-weighted cap (METHOD.md claims agreement to 1e-3 over the whole range).
#include "util/kernel_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

// 1/pi * integral over the cap of max(0, n . w) dw, by the midpoint rule on a grid uniform
// in solid angle (cos theta from cos alpha to 1, phi around the cap axis).
double integrateCap(double Omega, double cb, int steps = 400) {
  const double cosAlpha = 1.0 - Omega / (2.0 * kPi);
  const double sb = std::sqrt(std::max(0.0, 1.0 - cb * cb));
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double cosTheta = cosAlpha + (1.0 - cosAlpha) * (i + 0.5) / steps;
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
    for (int j = 0; j < steps; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / steps;
      // Axis along z, normal n = (sb, 0, cb).
      sum += std::max(0.0, sb * sinTheta * std::cos(phi) + cb * cosTheta);
    }
  }
  return Omega / kPi * sum / (static_cast<double>(steps) * steps);
}

TEST(Acap, MatchesNumericalIntegrationOverTheWholeRange) {
  for (double Omega : {1e-3, 0.05, 0.5, 1.0, 2.0, kPi, 4.0, 5.5, 2.0 * kPi}) {
    for (double cb : {-1.0, -0.8, -0.4, -0.1, 0.0, 0.15, 0.5, 0.85, 1.0}) {
      const double expected = integrateCap(Omega, cb);
      // Absolute 1e-3 (METHOD.md's claim) and 1% relative, so that the small values (a tiny
      // cap, one mostly below the horizon) are checked too, not passed by any value near 0.
      const double tolerance = std::min(1e-3, std::max(1e-2 * expected, 1e-7));
      EXPECT_NEAR(mathd::aofAcap(Omega, cb), expected, tolerance) << "Omega " << Omega << " cb " << cb;
      EXPECT_NEAR(mathf::aofAcap(static_cast<float>(Omega), static_cast<float>(cb)), expected,
                  std::max(tolerance, 1e-6))
          << "float, Omega " << Omega << " cb " << cb;
    }
  }
}

TEST(Acap, ClosedFormLimits) {
  for (double cb : {-1.0, -0.3, 0.0, 0.4, 1.0}) {
    // A hemisphere: A = (1 + cos beta) / 2.
    EXPECT_NEAR(mathd::aofAcap(2.0 * kPi, cb), 0.5 * (1.0 + cb), 1e-12) << cb;
    EXPECT_EQ(mathd::aofAcap(0.0, cb), 0.0);
  }
  // A cap wholly above the horizon: cos(beta) sin^2(alpha).
  const double Omega = 0.3, s2 = 1.0 - std::pow(1.0 - Omega / (2.0 * kPi), 2);
  EXPECT_NEAR(mathd::aofAcap(Omega, 0.9), 0.9 * s2, 1e-12);
  EXPECT_EQ(mathd::aofAcap(Omega, -0.9), 0.0);
  // Out-of-domain inputs are clamped, never NaN.
  EXPECT_NEAR(mathd::aofAcap(9.0, 1.0), 1.0, 1e-12);
  EXPECT_EQ(mathd::aofAcap(-1.0, 0.5), 0.0);
  EXPECT_NEAR(mathd::aofAcap(1.0, 1.5), mathd::aofAcap(1.0, 1.0), 1e-12);
}

TEST(Acap, ContinuousAcrossTheHorizonCase) {
  // The two branches of the closed form meet where cos^2(beta) = sin^2(alpha).
  for (double Omega : {0.2, 1.0, 3.0}) {
    const double s2 = 1.0 - std::pow(1.0 - Omega / (2.0 * kPi), 2);
    const double edge = std::sqrt(s2);
    EXPECT_NEAR(mathd::aofAcap(Omega, edge - 1e-9), mathd::aofAcap(Omega, edge + 1e-9), 1e-6);
    EXPECT_NEAR(mathd::aofAcap(Omega, -edge - 1e-9), mathd::aofAcap(Omega, -edge + 1e-9), 1e-6);
  }
}

}  // namespace
}  // namespace aof
