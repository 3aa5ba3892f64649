// The receivers a scene has near one occluder, and a field's error on them: what
// `--max-error` estimates and compares with its target (docs/BATCH.md, issue 13).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <aof/accuracy.h>
#include <aof/field.h>
#include <aof/mesh.h>
#include <aof/points_csv.h>
#include <aof/scene.h>
#include <aof/scene_plan.h>

namespace aof {

// How far from an occluder's field centre its scene receivers are sampled, in its bounding
// radii: A <= 1 / r^2 there (an occluder within its bounding sphere), and the contact shadows
// a user looks at lie well inside.
constexpr double kReceiverReachRadii = 3.0;

// Points where the scene receives occlusion from `instances` (objects sharing one field: a PlannedField's):
// per instance, `count` points uniform over the ground square's part within
// kReceiverReachRadii bounding radii of its field centre (facing up), and `count` points
// uniform over each other receiving object's surface of which those within that reach are
// kept (facing out of their triangles); in the occluder's mesh coordinates, deterministic.
std::vector<ReceiverPoint> sceneReceiversNear(const Scene& scene, const SceneMeshes& meshes,
                                              const SceneReach& reach, const std::vector<std::size_t>& instances,
                                              std::size_t count, std::uint64_t seed);

// A field's error on receivers, beside what the method's cap model itself makes there.
struct FieldErrorEstimate {
  std::size_t receivers = 0;  // all of them but the hidden; the statistics are over the near ones
  // Receivers every ground-truth ray from which hits the occluder (inside it, or on the ground
  // under a face that rests on it): no camera outside the occluder sees them, so they are left
  // out of the statistics; counted here.
  std::size_t hidden = 0;
  ErrorStats field;           // the field against ray-traced ground truth, where A >= 0.02
  ErrorStats capModel;        // the cap model with exact Omega and Upsilon: no bake does better
  double groundTruthNoise = -1;  // the ground truth's own Monte Carlo error there
};

// Evaluates fields of one mesh (which must outlive it) at fixed receivers: the ground truth
// (1024 rays each, and a second 1024 for its noise) and the cap model (exact Omega and
// Upsilon from 4096 rays) are traced once, on the first call, and the hidden receivers
// (FieldErrorEstimate::hidden) dropped; every field is then compared with them at the same
// points.
class FieldErrorEstimator {
 public:
  FieldErrorEstimator(const Mesh& mesh, std::vector<ReceiverPoint> receivers);
  ~FieldErrorEstimator();
  // What any field of the method makes there at best: the cap model's error (field unset).
  FieldErrorEstimate floor();
  FieldErrorEstimate estimate(const Field& field);

  static constexpr int kRays = 1024;

 private:
  EvalReport& traced();
  const Mesh& mesh_;
  std::vector<ReceiverPoint> receivers_;
  std::unique_ptr<EvalReport> traced_;  // the ground truth and cap model, once
  std::size_t hidden_ = 0;
};

}  // namespace aof
