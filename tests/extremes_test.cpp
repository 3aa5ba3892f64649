// Numerical stability at the extremes (docs/ROBUSTNESS.md): along the radius, solid angles
// at 0 and 2 pi, normals from facing to grazing to away, degenerate occluders, ill-posed fits,
// fp16 storage, and a randomised sweep that no NaN or Inf survives. Each expectation is
// independent of the code under test: the sphere's closed form, or Embree ground truth.
#include <aof/bake.h>
#include <aof/error.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/field_io.h>
#include <aof/ground_truth.h>
#include "util/kernel_math.h"
#include <aof/receiver_sets.h>
#include <aof/presets.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.14159265358979323846;

BakeSettings draft() { return bakePreset("draft"); }

// The unit sphere's exact AO for a receiver at distance d >= 1 from its centre whose normal
// makes angle beta with the direction to the centre: the cap of half-angle asin(1/d).
// Between the icosphere's facets and the unit sphere (d < 1) the cap is a hemisphere.
double sphereAo(double d, double cosBeta) {
  d = std::max(d, 1.0);
  return mathd::aofAcap(2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (d * d))), cosBeta);
}

class SphereField : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new Mesh(loadMesh("builtin:sphere"));
    field_ = new FieldEvaluator(bakeField(*mesh_, BakeSettings{}, test::openCl()));
    frame_ = new FieldFrame(computeFieldFrame(*mesh_));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    delete field_;
    delete frame_;
  }
  // A at distance r (bounding radii) from o along w, the normal towards o rotated by beta.
  static double at(const glm::dvec3& w, double r, double beta = 0.0) {
    const glm::dvec3 side = glm::normalize(glm::cross(w, std::fabs(w.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 n = -std::cos(beta) * w + std::sin(beta) * side;
    const Field& f = field_->field();
    return field_->occlusion(f.centre + f.boundingRadius * r * w, n);
  }
  static std::vector<glm::dvec3> directions() {
    std::vector<glm::dvec3> result;
    std::mt19937 random(5);
    std::normal_distribution<double> gaussian;
    for (int i = 0; i < 40; ++i)
      result.push_back(glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))));
    result.push_back({1, 0, 0});  // a face centre
    result.push_back(glm::normalize(glm::dvec3(1, 1, 1)));  // a cube corner
    result.push_back(glm::normalize(glm::dvec3(1, 1, 0)));  // a cube edge
    return result;
  }
  static Mesh* mesh_;
  static FieldEvaluator* field_;
  static FieldFrame* frame_;
};
Mesh* SphereField::mesh_ = nullptr;
FieldEvaluator* SphereField::field_ = nullptr;
FieldFrame* SphereField::frame_ = nullptr;

// Just outside the hull (r -> r0+), at r0, inside down to the centre: finite, in [0, 1],
// continuous across r0, A0 (1, closed) at the centre, and the analytic value outside.
// Measured: outside error max 0.023 (near contact, where the icosphere is not the sphere);
// jump across r0 below 1e-5.
TEST_F(SphereField, AlongTheRadiusIntoTheHull) {
  double worstOutside = 0;
  for (const glm::dvec3& w : directions()) {
    const double r0 = frame_->r0(w);
    for (double r : {0.0, 1e-30, 1e-6, 0.1, 0.5, 0.9 * r0, r0 * (1 - 1e-7), r0, r0 * (1 + 1e-7), r0 + 1e-4}) {
      const double A = at(w, r);
      ASSERT_TRUE(std::isfinite(A)) << r;
      EXPECT_GE(A, 0.0);
      EXPECT_LE(A, 1.0);
    }
    EXPECT_FLOAT_EQ(at(w, 0.0), field_->field().A0);
    EXPECT_NEAR(at(w, r0 * (1 - 1e-6)), at(w, r0 * (1 + 1e-6)), 1e-4) << "jump across r0";
    for (double d : {1e-3, 0.02, 0.1, 0.5, 2.0}) {
      const double r = r0 + d, expected = sphereAo(r * field_->field().boundingRadius, 1.0);
      worstOutside = std::max(worstOutside, std::fabs(at(w, r) - expected));
    }
  }
  std::printf("sphere: max |A - analytic| outside the hull %.4f\n", worstOutside);
  EXPECT_LT(worstOutside, 0.05);
}

// Around r_near and r_far, and far beyond: the fade is continuous, A is exactly 0 at and
// beyond r_far (also for an infinite distance), and NaN positions give 0, not NaN.
TEST_F(SphereField, AroundRNearRFarAndFarBeyond) {
  const Field& f = field_->field();
  for (const glm::dvec3& w : directions()) {
    const double rNear = f.rNear, rFar = f.rFar;
    EXPECT_NEAR(at(w, rNear * (1 - 1e-6)), at(w, rNear * (1 + 1e-6)), 1e-5);
    EXPECT_NEAR(at(w, rNear), sphereAo(rNear * f.boundingRadius, 1.0), 0.01);
    EXPECT_LT(at(w, rFar * (1 - 1e-4)), 1e-4);
    for (double r : {rFar, rFar * (1 + 1e-7), 100.0, 1e30, std::numeric_limits<double>::infinity()})
      EXPECT_EQ(at(w, r), 0.0) << r;
  }
  EXPECT_EQ(field_->occlusion(glm::dvec3(NAN, 0, 0), {0, 0, 1}), 0.0f);
}

// Normals from facing the occluder through grazing to facing away: the analytic cap integral
// (the sphere is a cap, exactly), and exactly 0 once the cap is below the horizon.
TEST_F(SphereField, NormalsFacingGrazingAndAway) {
  double worst = 0;
  for (const glm::dvec3& w : directions()) {
    for (double d : {0.05, 0.5, 2.0}) {
      const double r = frame_->r0(w) + d;
      for (double beta : {0.0, 0.5, 1.0, kPi / 2 - 1e-3, kPi / 2, kPi / 2 + 1e-3, 2.5, kPi}) {
        const double A = at(w, r, beta);
        ASSERT_TRUE(std::isfinite(A));
        worst = std::max(worst, std::fabs(A - sphereAo(r * field_->field().boundingRadius, std::cos(beta))));
      }
      EXPECT_EQ(at(w, r, kPi), 0.0) << "facing away from a cap smaller than a hemisphere";
    }
  }
  std::printf("sphere: max |A - analytic| over normals %.4f\n", worst);
  EXPECT_LT(worst, 0.05);
}

// The closed-form cap integral at and beyond a hemisphere: clamped to the model's domain,
// finite, in [0, 1], and a hemisphere gives (1 + cos beta) / 2.
TEST(Extremes, CapsAtAndBeyondAHemisphere) {
  for (double Omega : {2 * kPi * (1 - 1e-9), 2 * kPi, 2 * kPi * (1 + 1e-9), 3 * kPi, 4 * kPi, 1e30, -1.0, 0.0}) {
    for (double cb : {-1.0, -1e-9, 0.0, 1e-9, 1.0, 1.5, -1.5}) {
      const double A = mathd::aofAcap(Omega, cb);
      const float Af = mathf::aofAcap(static_cast<float>(Omega), static_cast<float>(cb));
      ASSERT_TRUE(std::isfinite(A) && std::isfinite(Af)) << Omega << " " << cb;
      EXPECT_GE(A, 0.0);
      EXPECT_LE(A, 1.0);
      EXPECT_NEAR(A, Af, 1e-5);
      if (Omega >= 2 * kPi) {
        EXPECT_NEAR(A, 0.5 * (1 + std::clamp(cb, -1.0, 1.0)), 1e-6);
      }
      if (Omega <= 0.0) {
        EXPECT_EQ(A, 0.0);
      }
    }
  }
}

// Mean |A_field - A_ground truth| over shell receivers where the ground truth is not
// negligible (>= 0.02), and how many there were.
struct NearError {
  double mae = 0, meanAo = 0;
  std::size_t points = 0;
};
NearError nearError(const Mesh& mesh, const FieldEvaluator& field, std::size_t count = 300) {
  const RayTracedOccluder occluder(mesh);
  NearError e;
  for (const auto& p : makeReceiverSet(mesh, ReceiverSet::Shell, count, 3)) {
    const double A = field.occlusion(p.position, p.normal);
    EXPECT_TRUE(std::isfinite(A) && A >= 0.0 && A <= 1.0) << mesh.source;
    const double truth = occluder.ambientOcclusion(p.position, p.normal, 256, 1);
    if (truth < 0.02) continue;
    e.mae += std::fabs(A - truth);
    e.meanAo += truth;
    ++e.points;
  }
  if (e.points) e.mae /= e.points, e.meanAo /= e.points;
  return e;
}

Mesh needle() {
  // A cylinder 1 long and 1e-3 thick, capped: a bounding radius 500 times its thickness.
  Mesh mesh;
  mesh.source = "needle";
  const int segments = 16;
  for (int end = 0; end < 2; ++end)
    for (int i = 0; i < segments; ++i) {
      const double phi = 2 * kPi * i / segments;
      mesh.positions.push_back({5e-4 * std::cos(phi), 5e-4 * std::sin(phi), end ? 0.5 : -0.5});
    }
  mesh.positions.push_back({0, 0, -0.5});
  mesh.positions.push_back({0, 0, 0.5});
  const std::uint32_t bottom = 2 * segments, top = bottom + 1;
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(segments); ++i) {
    const std::uint32_t j = (i + 1) % segments;
    mesh.triangles.push_back({i, j, segments + j});
    mesh.triangles.push_back({i, segments + j, segments + i});
    mesh.triangles.push_back({bottom, j, i});
    mesh.triangles.push_back({top, segments + i, segments + j});
  }
  return mesh;
}

Mesh singleTriangle() {
  Mesh mesh;
  mesh.source = "triangle";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

// The box, unwelded (every triangle its own vertices) and with zero-area faces: repeated
// corners, and three collinear points.
Mesh boxWithDuplicatesAndZeroAreaFaces() {
  const Mesh box = loadMesh("builtin:box");
  Mesh mesh;
  mesh.source = "box with duplicates";
  for (const auto& tri : box.triangles) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (auto v : tri) mesh.positions.push_back(box.positions[v]);
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base, base + 1});  // two corners the same
  }
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.push_back(box.positions[0]);
  mesh.positions.push_back(0.5 * (box.positions[0] + box.positions[1]));
  mesh.positions.push_back(box.positions[1]);
  mesh.triangles.push_back({base, base + 1, base + 2});  // collinear
  return mesh;
}

// Degenerate occluders bake to finite fields that agree with ray-traced ground truth near the
// occluder, within bounds set from measurement (flat and thin shapes are the model's worst
// case, docs/ACCURACY.md); the bound is well below the mean AO each one measures.
TEST(Extremes, DegenerateOccludersAgreeWithGroundTruth) {
  struct Case {
    Mesh mesh;
    double maxMae;
  };
  std::vector<Case> cases;
  cases.push_back({singleTriangle(), 0.02});  // flat, a sheet: measured 0.0066 (0.069 before sheets' regions)
  cases.push_back({needle(), 0.06});
  cases.push_back({boxWithDuplicatesAndZeroAreaFaces(), 0.06});
  cases.push_back({loadMesh(test::sharedMesh("woody.obj")), 0.02});   // exactly flat: measured 0.0058 (0.065 before)
  cases.push_back({loadMesh(test::sharedMesh("teapot.obj")), 0.06});  // open
  cases.push_back({loadMesh(test::sharedMesh("beetle.obj")), 0.06});  // non-manifold
  Mesh far = loadMesh(test::sharedMesh("suzanne.obj"));
  for (auto& p : far.positions) p += glm::dvec3(3e6, -1e6, 2e6);  // far from its own origin
  far.source = "suzanne 3e6 away";
  cases.push_back({far, 0.06});
  for (const auto& c : cases) {
    const Field field = bakeField(c.mesh, draft(), test::openCl());
    const NearError e = nearError(c.mesh, FieldEvaluator(field));
    std::printf("%-22s near-occluder MAE %.4f (mean AO %.3f, %zu points)\n", c.mesh.source.c_str(), e.mae, e.meanAo,
                e.points);
    EXPECT_GT(e.points, 20u) << c.mesh.source;
    EXPECT_LT(e.mae, c.maxMae) << c.mesh.source;
    EXPECT_LT(e.mae, 0.5 * e.meanAo) << c.mesh.source;
  }
}

// Texels that see nothing (edge-on to a single triangle: Omega = 0 along the whole ray) give
// no occlusion; receivers almost touching a very large flat occluder see Omega -> 2 pi.
TEST(Extremes, SolidAnglesAtZeroAndTwoPi) {
  const Mesh triangle = singleTriangle();
  const FieldEvaluator edgeOn(bakeField(triangle, draft(), test::openCl()));
  for (double x : {-3.0, 2.0, 5.0}) EXPECT_LT(edgeOn.occlusion({x, x + 0.5, 0.0}, {0, 0, 1}), 0.02) << x;

  Mesh plane;  // 1000 x 1000, flat
  plane.source = "large plane";
  plane.positions = {{-500, 0, -500}, {500, 0, -500}, {500, 0, 500}, {-500, 0, 500}};
  plane.triangles = {{0, 2, 1}, {0, 3, 2}};
  const FieldEvaluator field(bakeField(plane, draft(), test::openCl()));
  const RayTracedOccluder occluder(plane);
  // Above the centre, off it, and 1e-3 above it 7.6 from the middle (within a texel of the
  // plane as seen from o: both sides blended to 0.5 before sheets, docs/ROBUSTNESS.md).
  for (const glm::dvec3 x : {glm::dvec3(0, 1e-3, 0), glm::dvec3(0.3, 1.0, -0.2), glm::dvec3(3, 20, -7),
                             glm::dvec3(7.6, 1e-3, 0)}) {
    const double height = x.y;
    const double A = field.occlusion(x, {0, -1, 0}), truth = occluder.ambientOcclusion(x, {0, -1, 0}, 256, 1);
    std::printf("large plane, %g above: A %.4f, ground truth %.4f\n", height, A, truth);
    EXPECT_GT(truth, 0.99);
    EXPECT_NEAR(A, truth, 0.05) << height;
    EXPECT_LT(field.occlusion(x, {0, 1, 0}), 0.02) << "facing away from the plane";
  }
}

// Very long radial ranges (r_far 1000, nearest sample 1e-4: distances over 7 decades) stay
// well conditioned: the sphere's analytic AO at every decade.
TEST(Extremes, VeryLongRadialRange) {
  const Mesh sphere = loadMesh("builtin:sphere");
  BakeSettings settings = draft();
  settings.rFar = 1000.0f;
  settings.rNear = 900.0f;
  settings.sampling.nearestDistance = 1e-4f;
  settings.sampling.radialSamples = 12;
  const FieldEvaluator field(bakeField(sphere, settings, test::openCl()));
  const FieldFrame frame = computeFieldFrame(sphere);
  const Field& f = field.field();
  for (const glm::dvec3 w : {glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(1, -2, 0.5))}) {
    for (double d : {1e-4, 1e-2, 1.0, 10.0, 100.0}) {
      const double r = frame.r0(w) + d;
      const double A = field.occlusion(f.centre + f.boundingRadius * r * w, -w);
      EXPECT_NEAR(A, sphereAo(r * f.boundingRadius, 1.0), 0.03 + 0.1 * sphereAo(r * f.boundingRadius, 1.0)) << d;
    }
  }
}

// The fit on its own: all-parallel directions (every sample's Upsilon the same, as along a
// ray towards a distant occluder) and 10% noise on Omega give finite models that fit the data
// as well as the noise-free truth does (least squares: the residual against the samples, in
// the fit's own weighting by aofOmegaSensitivity, is no larger than the truth's, up to the
// model's own 0.008 sr error on a sphere), and C0 on the samples' common line.
TEST(Extremes, FitsWithParallelDirectionsAndNoise) {
  for (const double sigma : {0.0, 0.1}) {
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, sigma);
  const glm::dvec3 w = glm::normalize(glm::dvec3(0.3, 0.4, 0.8));
  std::vector<double> points, coverage, truth;
  const int radial = 8;
  for (int k = 0; k < radial; ++k) {
    const double r = 1.02 * std::pow(7.0 / 1.02, k / double(radial - 1));
    truth.push_back(2 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (r * r))));
    const double Omega = truth.back() * (1.0 + noise(random));
    points.insert(points.end(), {r * w.x, r * w.y, r * w.z, r});
    coverage.insert(coverage.end(), {Omega, -Omega * w.x, -Omega * w.y, -Omega * w.z});  // all towards o
  }
  const FitProblem problem = test::oneTexelFit(points, coverage, 1.0, 8.0);
  std::vector<TexelModel> models;
  fitTexelsReference(problem, models);
  auto openClModels = models;
  test::openCl().fitTexels(problem, openClModels);
  for (const auto& m : {models[0], openClModels[0]}) {
    for (double v : {m.a, m.b, m.c, m.d, m.e, m.C0[0], m.C0[1], m.C0[2], m.C1[0], m.C1[1], m.C1[2], m.C2[0], m.C2[1], m.C2[2]})
      ASSERT_TRUE(std::isfinite(v));
    double fitError = 0, fitResidual = 0, truthResidual = 0;
    for (int k = 0; k < radial; ++k) {
      const double r = points[4 * k + 3], v = mathd::aofOmegaNearTerm(r, 1.0, AOF_OMEGA_NEAR_SCALE);
      const double q = (m.a * r + m.b) * r + m.c + (m.d + m.e * v) * v;
      fitError += std::fabs(1.0 / q - truth[k]) / radial;
      const double weight = mathd::aofOmegaSensitivity(coverage[4 * k]);
      fitResidual += weight * std::pow(1.0 / q - coverage[4 * k], 2) / radial;
      truthResidual += weight * std::pow(truth[k] - coverage[4 * k], 2) / radial;
      const glm::dvec3 x(points[4 * k], points[4 * k + 1], points[4 * k + 2]);
      const glm::dvec3 centre = glm::dvec3(m.C0[0], m.C0[1], m.C0[2]) +
                                mathd::aofCentreDrift(points[4 * k + 3], 1.0, AOF_CENTRE_DRIFT_SCALE) * glm::dvec3(m.C1[0], m.C1[1], m.C1[2]) +
                                mathd::aofCentreDrift(points[4 * k + 3], 1.0, AOF_CENTRE_DRIFT_FAR_SCALE) * glm::dvec3(m.C2[0], m.C2[1], m.C2[2]);
      EXPECT_GT(glm::dot(glm::normalize(centre - x), -w), 0.999) << k;
    }
    std::printf("noise %.2f: mean |Omega fit - truth| %.4f sr; weighted RMS residual fit %.4f, truth %.4f sr\n", sigma,
                fitError, std::sqrt(fitResidual), std::sqrt(truthResidual));
    EXPECT_LT(std::sqrt(fitResidual), std::sqrt(truthResidual) + 0.01);
    EXPECT_LT(fitError, sigma == 0.0 ? 0.02 : 0.1);
  }
  }
}

// fp16 storage: A from an fp16 field stays within a bound of the fp32 one over shell points.
// Measured max 2.1e-3 (beetle; spot 9.4e-4), mean 7e-5 or less (4.0e-3, 1.3e-3 and 9e-5 before
// the fit rounded a to fp16's precision, aofFitOmega): fits whose radial terms would cancel
// more than fp16 holds keep three terms (AOF_Q_CANCELLATION; without it beetle's max was
// 1.2e-2); bound 5e-3, a fifth of the bake's own error against ground truth. woody is a sheet:
// its region's edges are fp32 in either payload, so its A over it does not move (max 2.4e-4;
// 1.25e-2 when a half-plane model followed fp16's r0 - r there).
TEST(Extremes, Fp16StorageErrorIsBounded) {
  for (const char* name : {"spot.obj", "woody.obj", "beetle.obj"}) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    const Field full = bakeField(mesh, draft(), test::openCl());
    const FieldEvaluator fp32(full), fp16(decodeField(encodeField(full, PayloadFormat::Float16), "fp16"));
    double worst = 0, mean = 0;
    const auto receivers = makeReceiverSet(mesh, ReceiverSet::Shell, 500, 4);
    for (const auto& p : receivers) {
      const double difference = std::fabs(fp32.occlusion(p.position, p.normal) - fp16.occlusion(p.position, p.normal));
      worst = std::max(worst, difference);
      mean += difference / receivers.size();
    }
    std::printf("%s: |A fp16 - A fp32| max %.5f, mean %.6f\n", name, worst, mean);
    EXPECT_LT(worst, 5e-3) << name;
  }
}

// Random triangle soups at random scales and places, random (small) settings, queried at
// random points (inside the hull, at it, far away, at the centre) with random, unnormalised
// and degenerate normals: no NaN or Inf reaches a field file or an occlusion value.
TEST(Extremes, RandomisedSweepNeverProducesNanOrInf) {
  std::mt19937 random(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int round = 0; round < 12; ++round) {
    const double scale = std::pow(10.0, 8.0 * (unit(random) + 1.0) / 2.0 - 4.0);  // 1e-4 .. 1e4
    const glm::dvec3 offset = 1e6 * glm::dvec3(unit(random), unit(random), unit(random)) * double(round % 3);
    Mesh mesh;
    mesh.source = "soup " + std::to_string(round);
    const int triangles = 1 + round * 7;
    for (int t = 0; t < triangles; ++t) {
      const glm::dvec3 centre(unit(random), unit(random), unit(random));
      const double size = round % 2 ? 0.05 : 1.0;
      for (int k = 0; k < 3; ++k) {
        // Some soups flat (z = 0) and some with repeated corners.
        glm::dvec3 p = centre + size * glm::dvec3(unit(random), unit(random), unit(random));
        if (round % 4 == 1) p.z = 0.0;
        mesh.positions.push_back(offset + scale * p);
      }
      const auto base = static_cast<std::uint32_t>(3 * t);
      mesh.triangles.push_back({base, base + 1, round % 5 == 2 ? base + 1 : base + 2});
    }
    if (round % 5 == 2) mesh.triangles.push_back({0, 1, 2});  // at least one with area
    BakeSettings settings = draft();
    settings.faceSize = 2 + round % 5;
    settings.sampling.radialSamples = 3 + round % 4;
    settings.sampling.coverageFaceSize = 4 + 4 * (round % 3);
    settings.sampling.nearestDistance = round % 2 ? 1e-4f : 0.3f;
    Field field;
    try {
      field = bakeField(mesh, settings, test::openCl());
    } catch (const Error& error) {
      // A soup may have no extent to bake (every corner the same point): a clear input error.
      EXPECT_EQ(error.kind(), ErrorKind::Input) << error.what();
      continue;
    }
    const auto bytes = encodeField(field, round % 2 ? PayloadFormat::Float16 : PayloadFormat::Float32);
    const FieldEvaluator evaluator(decodeField(bytes, mesh.source));  // the reader rejects NaN/Inf
    for (int q = 0; q < 400; ++q) {
      const double r = std::pow(10.0, 3.0 * (unit(random) + 1.0) - 4.0) * (q % 7 == 0 ? 0.0 : 1.0);
      const glm::dvec3 direction = glm::normalize(glm::dvec3(unit(random), unit(random), unit(random)) + 1e-9);
      const glm::dvec3 x = field.centre + field.boundingRadius * r * direction;
      glm::dvec3 n(unit(random), unit(random), unit(random));
      if (q % 11 == 0) n *= 1e-20;  // nearly zero
      if (q % 13 == 0) n = glm::dvec3(0.0);
      const float A = evaluator.occlusion(x, glm::length(n) > 0 ? glm::normalize(n) : n);
      ASSERT_TRUE(std::isfinite(A)) << mesh.source << " r " << r;
      ASSERT_GE(A, 0.0f);
      ASSERT_LE(A, 1.0f);
    }
  }
}

}  // namespace
}  // namespace aof
