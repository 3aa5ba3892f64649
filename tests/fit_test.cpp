// The Omega fit against a fit computed differently (issue 19 item 3): Levenberg-Marquardt in
// the kernels' shared math (float on OpenCL, double on the reference path) against a plain
// Nelder-Mead search in double on the same objective, on dense radial samples of curves the
// model meets in practice. Least squares has one answer: both must reach the same objective
// and the same Omega curve.
#include <aof/bake.h>
#include "util/kernel_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

// The Omega model's (a, b, c, d, e): 1 / (a r^2 + b r + c + d v + e v^2), v = aofOmegaNearTerm.
constexpr int kUnknowns = 5;
using Theta = std::array<double, kUnknowns>;

// Nelder-Mead on f from `start`, restarted until it stops improving.
Theta nelderMead(const std::function<double(const Theta&)>& f, Theta start, double step) {
  for (int restart = 0; restart < 30; ++restart) {
    std::array<Theta, kUnknowns + 1> simplex;
    simplex[0] = start;
    for (int i = 0; i < kUnknowns; ++i) {
      simplex[i + 1] = start;
      simplex[i + 1][i] += step * std::max(std::fabs(start[i]), 1e-3);
    }
    std::array<double, kUnknowns + 1> value;
    for (int i = 0; i <= kUnknowns; ++i) value[i] = f(simplex[i]);
    for (int iteration = 0; iteration < 6000; ++iteration) {
      std::array<int, kUnknowns + 1> order;
      for (int i = 0; i <= kUnknowns; ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
      const int best = order[0], worst = order[kUnknowns], second = order[kUnknowns - 1];
      Theta centroid{};
      for (int k = 0; k < kUnknowns; ++k)
        for (int i = 0; i < kUnknowns; ++i) centroid[i] += simplex[order[k]][i] / kUnknowns;
      auto along = [&](double t) {
        Theta p;
        for (int i = 0; i < kUnknowns; ++i) p[i] = centroid[i] + t * (simplex[worst][i] - centroid[i]);
        return p;
      };
      const Theta reflected = along(-1.0);
      const double fr = f(reflected);
      if (fr < value[best]) {
        const Theta expanded = along(-2.0);
        const double fe = f(expanded);
        if (fe < fr) simplex[worst] = expanded, value[worst] = fe;
        else simplex[worst] = reflected, value[worst] = fr;
      } else if (fr < value[second]) {
        simplex[worst] = reflected, value[worst] = fr;
      } else {
        const Theta contracted = along(0.5);
        const double fc = f(contracted);
        if (fc < value[worst]) {
          simplex[worst] = contracted, value[worst] = fc;
        } else {
          for (int k = 1; k <= kUnknowns; ++k) {
            for (int i = 0; i < kUnknowns; ++i) simplex[order[k]][i] = 0.5 * (simplex[order[k]][i] + simplex[best][i]);
            value[order[k]] = f(simplex[order[k]]);
          }
        }
      }
    }
    const int best = static_cast<int>(std::min_element(value.begin(), value.end()) - value.begin());
    if (restart > 0 && !(value[best] < f(start) * (1.0 - 1e-12))) return start;
    start = simplex[best];
    step *= 0.5;
  }
  return start;
}

TEST(Fit, LevenbergMarquardtReachesWhatADirectSearchFinds) {
  struct Curve {
    const char* name;
    std::function<double(double)> Omega;
    double rMin, rMax;
  };
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Curve curves[] = {
      {"sphere outside", [](double r) { return 2 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (r * r))); }, 1.02, 8.0},
      {"disc axis", [](double h) { return 2 * kPi * (1.0 - h / std::sqrt(1.0 + h * h)); }, 0.02, 8.0},
      {"box-like knee", [](double r) { return 4.0 / (1.0 + 3.0 * r * r * r); }, 0.05, 8.0},
  };
  for (const Curve& curve : curves) {
    for (const bool noisy : {false, true}) {
      const int radial = 24;  // dense, against the bake's 6
      std::vector<double> points, coverage;
      for (int k = 0; k < radial; ++k) {
        const double r = curve.rMin * std::pow(curve.rMax / curve.rMin, k / double(radial - 1));
        const double Omega = std::clamp(curve.Omega(r) * (noisy ? 1.0 + noise(random) : 1.0), 1e-6, 2 * kPi);
        points.insert(points.end(), {r, 0.0, 0.0, r});
        coverage.insert(coverage.end(), {Omega, -Omega, 0.0, 0.0});
      }
      double qPin = 0.0;  // the three terms' q at rMin, which the near terms' pass keeps
      // The near variable v (aofOmegaNearTerm) about the task's r0 = rMin: 1 there.
      auto nearTerm = [&](double r) { return mathd::aofOmegaNearTerm(r, curve.rMin, AOF_OMEGA_NEAR_SCALE); };
      auto modelQ = [&](const Theta& t, double r) {
        const double v = nearTerm(r);
        return (t[0] * r + t[1]) * r + t[2] + (t[3] + t[4] * v) * v;
      };
      for (const bool fourTerms : {false, true}) {
      const FitProblem problem = test::oneTexelFit(points, coverage, curve.rMin, curve.rMax, fourTerms);
      std::vector<TexelModel> reference, device;
      fitTexelsReference(problem, reference);
      device = reference;
      test::openCl().fitTexels(problem, device);
      const double rMin = curve.rMin;
      if (!fourTerms) qPin = (reference[0].a * rMin + reference[0].b) * rMin + reference[0].c;
      // The model the fit searches: three terms (d = e = 0), or five with q(rMin) kept at qPin
      // (c following the others).
      auto constrained = [&](Theta t) {
        if (!fourTerms) t[3] = t[4] = 0.0;
        else t[2] = qPin - ((t[0] * rMin + t[1]) * rMin + (t[3] + t[4] * nearTerm(rMin)) * nearTerm(rMin));
        return t;
      };
      // The objective the fit minimises, in r units, with its validity constraint as a wall.
      auto objective = [&](const Theta& searched) {
        const Theta t = constrained(searched);
        double sum = 0.0;
        for (int k = 0; k < radial; ++k) {
          const double r = points[4 * k + 3], q = modelQ(t, r);
          if (!(q >= 1.0 / (2 * kPi))) return 1e30;
          const double residual = coverage[4 * k] - 1.0 / q;
          sum += mathd::aofOmegaSensitivity(coverage[4 * k]) * residual * residual;
        }
        return sum;
      };
      const Theta direct =
          nelderMead(objective, {reference[0].a, reference[0].b, reference[0].c, reference[0].d, reference[0].e}, 0.3);
      const Theta fromScratch = nelderMead(objective, {1.0, 0.0, 0.5, 0.0, 0.0}, 0.5);
      const double best = std::min(objective(direct), objective(fromScratch));
      for (const auto& [name, m] : {std::pair{"double", reference[0]}, std::pair{"OpenCL", device[0]}}) {
        const double fitted = objective({m.a, m.b, m.c, m.d, m.e});
        const Theta winner = constrained(objective(direct) <= objective(fromScratch) ? direct : fromScratch);
        double curveGap = 0.0;
        for (int k = 0; k < radial; ++k) {
          const double r = points[4 * k + 3];
          curveGap = std::max(curveGap, std::fabs(1.0 / modelQ({m.a, m.b, m.c, m.d, m.e}, r) - 1.0 / modelQ(winner, r)));
        }
        std::printf("%-14s %s %-6s %s: objective %.6g (direct search %.6g), largest Omega gap %.2g sr\n", curve.name,
                    noisy ? "noisy" : "exact", name, fourTerms ? "five terms" : "three terms", fitted, best, curveGap);
        // Measured: the same objective to 6 digits and curves within 3.4e-5 sr (float) and 7e-6
        // (double) on all twelve; float stops where it can no longer resolve a decrease.
        EXPECT_LE(fitted, best * (std::string(name) == "double" ? 1.0001 : 1.001) + 1e-12) << curve.name << " " << name;
        EXPECT_LT(curveGap, 5e-4) << curve.name << " " << name;
      }
      }
    }
  }
}

// The direction model (docs/BAKE.md, "Direction model"): samples whose Upsilon points at a
// centre that moves with distance, C0 + C1 (1 / (1 + r) - 1 / (1 + r0)), are followed by both
// precisions at every distance of the radial range, between the samples too (one radial line does not fix C0 and
// C1 themselves: each sample constrains only its direction); without the drift (a sheet's
// fit) C1 stays exactly 0 and one centre is what is left, degrees off.
TEST(Fit, DirectionModelRecoversACentreThatMovesWithDistance) {
  const glm::dvec3 w = glm::normalize(glm::dvec3(0.2, -0.5, 0.8)), C0(0.1, 0.25, -0.2), C1(-0.6, 0.3, 0.45);
  const int radial = 6;
  std::vector<double> points, coverage;
  for (int k = 0; k < radial; ++k) {
    const double r = 0.62 + 0.02 * std::pow(7.38 / 0.02, k / double(radial - 1));  // the bake's spacing
    const glm::dvec3 x = r * w, upsilon = glm::normalize(C0 + mathd::aofCentreDrift(r, 0.6, AOF_CENTRE_DRIFT_SCALE) * C1 - x);
    const double Omega = 2 * kPi / (1.0 + 4.0 * (r - 0.6));
    points.insert(points.end(), {x.x, x.y, x.z, r});
    coverage.insert(coverage.end(), {Omega, Omega * upsilon.x, Omega * upsilon.y, Omega * upsilon.z});
  }
  for (const bool drift : {true, false}) {
    const FitProblem problem = test::oneTexelFit(points, coverage, 0.6, 8.0, drift);
    std::vector<TexelModel> reference, device;
    fitTexelsReference(problem, reference);
    test::openCl().fitTexels(problem, device);
    for (const auto& [name, m] : {std::pair{"double", reference[0]}, std::pair{"OpenCL", device[0]}}) {
      const glm::dvec3 fittedC0(m.C0[0], m.C0[1], m.C0[2]), fittedC1(m.C1[0], m.C1[1], m.C1[2]);
      double worstDegrees = 0.0;
      for (double r = 0.62; r < 8.0; r *= 1.05) {
        const glm::dvec3 model = glm::normalize(fittedC0 + mathd::aofCentreDrift(r, 0.6, AOF_CENTRE_DRIFT_SCALE) * fittedC1 - r * w);
        const glm::dvec3 truth = glm::normalize(C0 + mathd::aofCentreDrift(r, 0.6, AOF_CENTRE_DRIFT_SCALE) * C1 - r * w);
        worstDegrees = std::max(worstDegrees, std::acos(std::min(1.0, glm::dot(model, truth))) * 180.0 / kPi);
      }
      std::printf("%s, %s: C0 (%.4f, %.4f, %.4f), C1 (%.4f, %.4f, %.4f), worst direction %.3g degrees\n",
                  drift ? "drift" : "single centre", name, m.C0[0], m.C0[1], m.C0[2], m.C1[0], m.C1[1], m.C1[2],
                  worstDegrees);
      if (drift) {
        EXPECT_LT(worstDegrees, 0.2) << name;  // measured 0.06 / 0.07 (double / float: the ridge)
      } else {
        EXPECT_EQ(fittedC1, glm::dvec3(0.0)) << name;
        EXPECT_GT(worstDegrees, 2.0) << name << ": one centre cannot follow a moving one";
      }
    }
  }
}

}  // namespace
}  // namespace aof
