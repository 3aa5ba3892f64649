#include <aof/scene_receivers.h>

#include <aof/field_evaluator.h>
#include <aof/field_cache.h>
#include <aof/ground_truth.h>
#include <aof/scene_plan.h>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace aof {

namespace {

// A receiver at world point p facing n, in the mesh coordinates of `occluder`.
ReceiverPoint inMeshCoordinates(const SceneObject& occluder, const glm::dvec3& p, const glm::dvec3& n) {
  ReceiverPoint receiver;
  receiver.position = occluder.toMesh(p);
  receiver.normal = glm::normalize(glm::inverse(occluder.rotation) * n);
  return receiver;
}

}  // namespace

std::vector<ReceiverPoint> sceneReceiversNear(const Scene& scene, const SceneMeshes& meshes,
                                              const SceneReach& reach, const std::vector<std::size_t>& instances,
                                              std::size_t count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<ReceiverPoint> receivers;
  for (const std::size_t k : instances) {
    const SceneObject& occluder = scene.objects[k];
    const glm::dvec3 centre = occluder.toWorld(reach.frames[k]->centre);
    const double reachDistance = kReceiverReachRadii * reach.frames[k]->boundingRadius * occluder.scale;
    if (scene.hasGround) {
      // the disc of the ground plane within reach, uniform by area, clipped to the square
      const double height = centre.y - scene.groundHeight;
      const double discRadius = std::sqrt(std::max(0.0, reachDistance * reachDistance - height * height));
      const double half = 0.5 * scene.groundSize;
      for (std::size_t i = 0; i < count && discRadius > 0.0; ++i) {
        const double radius = discRadius * std::sqrt(uniform(random)), angle = 6.283185307179586 * uniform(random);
        const glm::dvec3 p(centre.x + radius * std::cos(angle), scene.groundHeight, centre.z + radius * std::sin(angle));
        if (std::fabs(p.x) <= half && std::fabs(p.z) <= half)
          receivers.push_back(inMeshCoordinates(occluder, p, {0.0, 1.0, 0.0}));
      }
    }
    for (std::size_t j = 0; j < scene.objects.size(); ++j) {
      const SceneObject& receiver = scene.objects[j];
      if (j == k || !receiver.receives) continue;
      if (glm::length(reach.boundCentres[j] - centre) - reach.boundRadii[j] >= reachDistance) continue;
      const Mesh& mesh = meshes[j];
      // triangles by area (cumulative), then uniform within the chosen one
      std::vector<double> cumulative;
      cumulative.reserve(mesh.triangles.size());
      double total = 0.0;
      for (const auto& t : mesh.triangles) {
        total += 0.5 * glm::length(glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                                              mesh.positions[t[2]] - mesh.positions[t[0]]));
        cumulative.push_back(total);
      }
      if (!(total > 0.0)) continue;
      for (std::size_t i = 0; i < count; ++i) {
        const double pick = uniform(random) * total;
        const std::size_t t = std::min<std::size_t>(
            std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(), cumulative.size() - 1);
        double s = uniform(random), r = uniform(random);
        if (s + r > 1.0) s = 1.0 - s, r = 1.0 - r;
        const auto& tri = mesh.triangles[t];
        const glm::dvec3 a = mesh.positions[tri[0]], b = mesh.positions[tri[1]], c = mesh.positions[tri[2]];
        const glm::dvec3 normal = glm::cross(b - a, c - a);
        if (!(glm::length(normal) > 0.0)) continue;
        const glm::dvec3 world = receiver.toWorld(a + s * (b - a) + r * (c - a));
        if (glm::length(world - centre) >= reachDistance) continue;
        // a point a hair off the surface along its normal, so that its own triangle is not hit
        const glm::dvec3 worldNormal = glm::normalize(receiver.rotation * normal);
        receivers.push_back(
            inMeshCoordinates(occluder, world + 1e-6 * reach.boundRadii[j] * worldNormal, worldNormal));
      }
    }
  }
  return receivers;
}

FieldErrorEstimator::FieldErrorEstimator(const Mesh& mesh, std::vector<ReceiverPoint> receivers)
    : mesh_(mesh), receivers_(std::move(receivers)) {}

FieldErrorEstimator::~FieldErrorEstimator() = default;

EvalReport& FieldErrorEstimator::traced() {
  if (!traced_) {
    const RayTracedOccluder occluder(mesh_);
    traced_ = std::make_unique<EvalReport>(traceGroundTruth(occluder, receivers_, kRays, 7));
    // Both ray sets fully blocked: the receiver is enclosed, and an error there is one no
    // render shows (the ground under a box resting on it took a draft field's estimate from
    // 0.0118 to 0.0563: Batch.EstimateLeavesOutReceiversEnclosedByTheOccluder).
    std::vector<ReceiverPoint> seen;
    std::vector<PointEvaluation> seenPoints;
    for (std::size_t i = 0; i < receivers_.size(); ++i) {
      const PointEvaluation& e = traced_->points[i];
      if (e.reference == 1.0 && e.referenceCheck == 1.0) continue;
      seen.push_back(receivers_[i]);
      seenPoints.push_back(e);
    }
    hidden_ = receivers_.size() - seen.size();
    receivers_ = std::move(seen);
    traced_->points = std::move(seenPoints);
    summarise(*traced_);
  }
  return *traced_;
}

FieldErrorEstimate FieldErrorEstimator::floor() {
  const EvalReport& report = traced();
  FieldErrorEstimate estimate;
  estimate.receivers = receivers_.size();
  estimate.hidden = hidden_;
  estimate.capModel = report.capModelNear;
  estimate.groundTruthNoise = report.groundTruthNoiseNear;
  return estimate;
}

FieldErrorEstimate FieldErrorEstimator::estimate(const Field& field) {
  EvalReport& report = traced();
  evaluateField(report, FieldEvaluator(field), receivers_);
  FieldErrorEstimate estimate = floor();
  estimate.field = report.fieldNear;
  return estimate;
}

}  // namespace aof
