// Error against ray-traced ground truth, decomposed (issue: accuracy): (1) the cap model
// with exact Omega and Upsilon, the method's own error; (2) the baked field, the total error.
#pragma once

#include <cstdint>
#include <vector>

#include <aof/field_evaluator.h>
#include <aof/ground_truth.h>
#include <aof/points_csv.h>

namespace aof {

struct ErrorStats {
  std::size_t count = 0;
  double meanReference = 0;                    // mean ground-truth A over the same points
  double mae = 0, rmse = 0, p95 = 0, max = 0;  // of |A - ground truth|
  double bias = 0;                             // mean of A - ground truth (negative: too light)
};

struct PointEvaluation {
  double reference = 0;        // ray-traced A
  double capModel = 0;         // Acap(exact Omega, n . exact Upsilon)
  double field = 0;            // the baked field
  double referenceCheck = -1;  // a second, independent ray-traced A (the noise estimate); -1: none
};

struct EvalReport {
  int rays = 0;
  double nearThreshold = 0.02;  // "near": ground truth A at least this
  ErrorStats capModel, field, capModelNear, fieldNear;
  // The ground truth's own Monte Carlo error near the occluder, estimated from a second,
  // independent set of rays per receiver: mean |A1 - A2| / sqrt(2) is the expected
  // |A1 - A| of one estimate when both errors are alike and independent. A floor under
  // every MAE of the report; -1 where no second estimate was made.
  double groundTruthNoiseNear = -1;
  std::vector<PointEvaluation> points;
};

// Receiver i's ray seed in a run seeded with `seed`: per receiver, so results do not depend
// on how receivers are split across threads.
inline std::uint64_t receiverSeed(std::uint64_t seed, std::size_t i) { return seed * 0x9E3779B97F4A7C15ull + i; }
// The seed of a receiver's second, independent ground-truth estimate (the noise estimate).
inline std::uint64_t checkSeed(std::uint64_t pointSeed) { return pointSeed ^ 0xD1B54A32D192ED03ull; }

// Ray-traced A at every receiver, `rays` each, receiver i seeded receiverSeed(seed, i), on
// every core.
std::vector<double> groundTruthAt(const RayTracedOccluder& occluder, const std::vector<ReceiverPoint>& receivers,
                                  int rays, std::uint64_t seed);

// The field-independent half of evaluateAgainstGroundTruth: ground truth, its noise check
// and the cap model at `receivers`, every field value 0.
EvalReport traceGroundTruth(const RayTracedOccluder& occluder, const std::vector<ReceiverPoint>& receivers, int rays,
                            std::uint64_t seed);
// Fills the report's field values from `field` at the same receivers, and its statistics.
void evaluateField(EvalReport& report, const FieldEvaluator& field, const std::vector<ReceiverPoint>& receivers);

// Evaluates at `receivers` (mesh coordinates): `rays` for A, 4 x `rays` over the sphere
// for Omega and Upsilon; deterministic for the same arguments (per-point seeds).
EvalReport evaluateAgainstGroundTruth(const RayTracedOccluder& occluder, const FieldEvaluator& field,
                                      const std::vector<ReceiverPoint>& receivers, int rays, std::uint64_t seed);

// Statistics of signed differences (A - ground truth) against the ground truth's values.
ErrorStats errorStats(const std::vector<double>& differences, const std::vector<double>& references);

// Fills the report's statistics from its points.
void summarise(EvalReport& report);

// What simplification alone does to occlusion: the ray-traced A of `simplified` against that
// of `full` at the same receivers with the same rays (common random numbers: rays that both
// meshes block or both miss cancel, so the difference is not Monte Carlo noise). Over the
// receivers where the full mesh's A is at least `nearThreshold`.
struct SimplificationEffect {
  ErrorStats near;  // A_simplified - A_full, meanReference = mean A_full
};
SimplificationEffect measureSimplificationEffect(const Mesh& full, const Mesh& simplified,
                                                 const std::vector<ReceiverPoint>& receivers, int rays,
                                                 std::uint64_t seed, double nearThreshold = 0.02);

}  // namespace aof
