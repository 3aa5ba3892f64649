#include <aof/batch.h>
#include <aof/error.h>
#include <aof/accuracy.h>
#include <aof/receiver_sets.h>
#include <aof/presets.h>
#include "mesh/simplify.h"
#include <aof/field_cache.h>
#include <aof/field_frame.h>
#include "util/log.h"
#include <aof/opencl_device.h>
#include <aof/scene_plan.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <exception>
#include <map>
#include <random>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace aof {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The steps --max-error climbs, cheapest first: draft and default, each then simplified only
// as far as its depth cube cannot see ("draft auto"; a preset's fixed triangle count can be
// much of a coarse field's error: the teapot's draft estimate 0.0181 becomes 0.0169 with a
// quarter of default's texels), then high. Not "high auto": four times default's fine texels
// times several times its triangles, for an error the cap model bounds anyway.
const std::vector<std::string>& accuracySteps() {
  static const std::vector<std::string> steps{"draft", "draft auto", "default", "default auto", "high"};
  return steps;
}

// The object's settings with a step's sampling resolution (face size, supersampling, radial
// samples, depth cube, simplification, filter); its r_far, r_near and p stay.
BakeSettings withStep(const BakeSettings& object, const std::string& step) {
  const bool automatic = step.size() > 5 && step.compare(step.size() - 5, 5, " auto") == 0;
  BakeSettings settings = bakePreset(automatic ? step.substr(0, step.size() - 5) : step);
  if (automatic) settings.sampling.simplifyTriangles = kSimplifyToResolution;
  settings.rFar = object.rFar;
  settings.rNear = object.rNear;
  settings.p = object.p;
  settings.maxBatchPoints = object.maxBatchPoints;
  return settings;
}

// Walks the item's settings (with an error target, the steps from the cheapest up until one's
// estimate (`estimator`, on the scene's receivers) meets it; the last is kept either way, and taken at once when the
// target is below the cap model's own error there), each field from the cache or, with a
// backend, baked and stored. Without a backend it only looks: nullopt when a bake is needed.
// Returns the field settled on; sets the item's key, settings, step and estimate; *baked when
// it baked anything.
std::optional<Field> settleItem(SceneBakeItem& item, const Mesh& mesh, const SceneBakeOptions& options,
                                const FieldCache& cache, const std::string& deviceClassName, BakeBackend* backend,
                                FieldErrorEstimator* estimator, bool* baked) {
  std::vector<std::string> steps = options.maxError > 0 ? accuracySteps() : std::vector<std::string>{""};
  if (options.maxError > 0) {
    AOF_CHECK(estimator);
    item.estimate = estimator->floor();
    if (options.maxError < item.estimate.capModel.mae) steps = {steps.back()};  // no bake can meet it
  }
  const BakeSettings objectSettings = item.settings;
  std::optional<Field> settled;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const BakeSettings settings = steps[k].empty() ? objectSettings : withStep(objectSettings, steps[k]);
    // An auto step after a preset that did not simplify this mesh would only lose triangles.
    if (settings.sampling.simplifyTriangles == kSimplifyToResolution && k > 0 &&
        mesh.triangles.size() <= withStep(objectSettings, steps[k - 1]).sampling.simplifyTriangles)
      continue;
    const std::string key = bakeKey(mesh, settings, options.sampler, deviceClassName);
    std::optional<Field> field = options.force ? std::nullopt : cache.load(key, mesh, settings);
    if (!field) {
      if (!backend) return std::nullopt;
      BakeStats stats;
      field = bakeField(mesh, settings, *backend, &stats);
      cache.store(key, *field);
      *baked = true;
      item.bakedTriangles = stats.triangles;
      item.simplifyDeviation = stats.simplifyDeviation;
      item.simplificationError =
          stats.bakedOccluder ? estimateSimplificationError(mesh, *stats.bakedOccluder) : ErrorStats{};
    }
    item.settings = settings;
    item.cacheKey = key;
    item.preset = steps[k];
    if (estimator) {
      item.estimate = estimator->estimate(*field);
      item.estimatedError = item.estimate.field.mae;
      item.targetMet = item.estimatedError <= options.maxError;
    }
    settled = std::move(field);
    if (!estimator || item.targetMet) break;
  }
  return settled;
}

std::string deviceClass(const std::string& spec, const std::string& sampler) {
  if (sampler != "opencl") return sampler;  // the CPU paths: the same everywhere
  return openClDeviceClass(spec);
}

std::uint32_t environmentNumber(const char* name, bool* present) {
  const char* text = std::getenv(name);
  *present = text && *text;
  if (!*present) return 0;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0' || value > 1000000)
    fail(ErrorKind::Usage, name, "=", text, " is not a shard number");
  return static_cast<std::uint32_t>(value);
}

}  // namespace

std::optional<Field> findSettledField(const Mesh& mesh, const BakeSettings& settings, const SceneBakeOptions& options,
                                      const FieldCache& cache, const std::string& deviceClassName,
                                      const std::vector<ReceiverPoint>& receivers) {
  SceneBakeItem item;
  item.settings = settings;
  bool baked = false;
  FieldErrorEstimator estimator(mesh, receivers);
  return settleItem(item, mesh, options, cache, deviceClassName, nullptr, &estimator, &baked);
}

ErrorStats estimateSimplificationError(const Mesh& full, const Mesh& simplified) {
  return measureSimplificationEffect(full, simplified, makeReceiverSet(full, ReceiverSet::Shell, 200, 7), 256, 7).near;
}

ErrorStats estimateLevelError(const Mesh& full, const FieldFrame& frame, const Mesh& level, double minDistance,
                              double maxDistance) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ReceiverPoint> receivers;
  for (int i = 0; i < 200; ++i) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double hullDistance = minDistance + unit(random) * (maxDistance - minDistance);
    const glm::dvec3 x = frame.centre + frame.boundingRadius * (frame.receiverStart(w) + hullDistance) * w;
    ReceiverPoint receiver;
    receiver.position = x;
    receiver.normal = -w;
    receivers.push_back(receiver);
  }
  return measureSimplificationEffect(full, level, receivers, 256, 7).near;
}

double levelReach(const BakeStats& stats, std::size_t level) {
  return level + 1 < stats.levels.size() ? stats.levels[level + 1].minDistance : 2.0 * stats.levels[level].minDistance;
}

std::vector<ErrorStats> estimateLevelErrors(const Mesh& full, const BakeStats& stats) {
  std::vector<ErrorStats> errors(stats.levels.size());
  if (stats.levels.size() < 2) return errors;
  const FieldFrame frame = computeFieldFrame(full);
  for (std::size_t l = 1; l < stats.levels.size(); ++l)
    errors[l] = estimateLevelError(full, frame, *stats.levels[l].mesh, stats.levels[l].minDistance, levelReach(stats, l));
  return errors;
}

void resolveShard(std::optional<std::uint32_t> index, std::optional<std::uint32_t> count, SceneBakeOptions& options) {
  bool present = false;
  if (!index) {
    const std::uint32_t slurm = environmentNumber("SLURM_ARRAY_TASK_ID", &present);
    if (present) {
      bool hasMin = false, hasCount = false;
      const std::uint32_t first = environmentNumber("SLURM_ARRAY_TASK_MIN", &hasMin);
      const std::uint32_t slurmCount = environmentNumber("SLURM_ARRAY_TASK_COUNT", &hasCount);
      if (slurm < first) fail(ErrorKind::Usage, "SLURM_ARRAY_TASK_ID ", slurm, " below SLURM_ARRAY_TASK_MIN ", first);
      index = slurm - first;
      if (!count && hasCount) count = slurmCount;
    } else {
      const std::uint32_t indexed = environmentNumber("JOB_COMPLETION_INDEX", &present);
      if (present) index = indexed;
    }
  }
  options.shardIndex = index.value_or(0);
  options.shardCount = count.value_or(1);
  if (options.shardCount < 1 || options.shardIndex >= options.shardCount)
    fail(ErrorKind::Usage, "shard index ", options.shardIndex, " outside [0, ", options.shardCount,
         ") (--shard-index, --shard-count, SLURM_ARRAY_TASK_*, JOB_COMPLETION_INDEX)");
}

namespace {

// Each distinct casting mesh's self-occlusion into the cache (what prepareScene reads), this
// shard's share of them in mesh-hash order, on the first device.
void bakeSceneSelfOcclusion(const ScenePlan& plan, const SceneBakeOptions& options, const FieldCache& cache,
                            const std::string& device, const std::string& deviceClassName, SceneBakeReport& report) {
  std::unique_ptr<BakeBackend> backend;
  for (std::size_t index = 0; index < plan.selfMeshes.size(); ++index) {
    if (index % options.shardCount != options.shardIndex) continue;
    bool baked = false;
    const auto self = settleSelfOcclusion(plan.meshes[plan.selfMeshes[index].front()], &cache, deviceClassName,
                                          [&]() -> BakeBackend& {
                                            if (!backend) backend = makeBakeBackend(options.sampler, device);
                                            return *backend;
                                          },
                                          options.force, &baked);
    if (!baked) {
      ++report.selfCached;
      continue;
    }
    ++report.selfBaked;
    report.selfSeconds += self->seconds;
  }
}

}  // namespace

std::shared_ptr<const SelfOcclusion> settleSelfOcclusion(const Mesh& mesh, const FieldCache* cache,
                                                         const std::string& deviceClassName,
                                                         const std::function<BakeBackend&()>& backend, bool force,
                                                         bool* baked) {
  const SelfOcclusionSettings settings;
  std::string key;
  if (cache) {
    key = selfOcclusionKey(mesh, settings, deviceClassName);
    if (!force)
      if (auto cached = cache->loadSelf(key, mesh)) {
        *baked = false;
        return std::make_shared<const SelfOcclusion>(std::move(*cached));
      }
  }
  auto self = std::make_shared<const SelfOcclusion>(bakeSelfOcclusion(mesh, settings, backend()));
  if (cache) cache->storeSelf(key, *self);
  *baked = true;
  return self;
}

SceneBakeReport bakeScene(const Scene& input, const SceneBakeOptions& options, const SceneBakeProgress& done) {
  const auto start = Clock::now();
  const ScenePlan plan = planScene(input, options.sampler, options.maxError);
  const Scene& scene = plan.scene;
  const SceneMeshes& meshes = plan.meshes;
  const FieldCache cache(options.cacheDirectory);
  const std::vector<std::string> devices = options.devices.empty() ? std::vector<std::string>{""} : options.devices;
  std::vector<std::string> classes;
  for (const auto& spec : devices) classes.push_back(deviceClass(spec, options.sampler));

  // The fields needed, one per distinct mesh content and settings (planScene).
  SceneBakeReport report;
  for (const PlannedSkip& skip : plan.skipped)
    report.skipped.push_back({skip.object, scene.objects[skip.object].name, skip.reason});
  for (const PlannedField& planned : plan.fields) {
    SceneBakeItem item;
    const std::size_t first = planned.objects.front();
    item.contentKey = planned.contentKey;
    item.mesh = scene.objects[first].mesh;
    item.triangles = meshes[first].triangles.size();
    item.settings = scene.objects[first].bake;
    item.objects = planned.objects;
    report.items.push_back(item);
  }

  // With a target, each field's estimate is measured on the scene's receivers near its instances.
  // (traced once per field, whatever the steps and device classes tried).
  std::vector<std::unique_ptr<FieldErrorEstimator>> estimators(report.items.size());
  if (options.maxError > 0)
    for (std::size_t i = 0; i < report.items.size(); ++i)
      if (i % options.shardCount == options.shardIndex)
        estimators[i] = std::make_unique<FieldErrorEstimator>(
            meshes[report.items[i].objects.front()],
            sceneReceiversNear(scene, meshes, plan.reach, report.items[i].objects, kEstimateReceivers, 7));

  // This shard's part; what the cache holds (for any device class present) is done.
  std::vector<std::size_t> work;
  std::size_t shardItems = 0, finished = 0;
  for (std::size_t i = 0; i < report.items.size(); ++i) shardItems += i % options.shardCount == options.shardIndex;
  for (std::size_t i = 0; i < report.items.size(); ++i) {
    SceneBakeItem& item = report.items[i];
    if (i % options.shardCount != options.shardIndex) continue;
    const Mesh& mesh = meshes[item.objects.front()];
    bool cached = false, baked = false;
    for (const auto& deviceClassName : classes) {
      SceneBakeItem tried = item;
      if (settleItem(tried, mesh, options, cache, deviceClassName, nullptr, estimators[i].get(), &baked).has_value()) {
        item = tried;
        item.status = SceneBakeItem::Status::Cached;
        item.device = deviceClassName;
        cached = true;
        break;
      }
    }
    if (cached) {
      ++finished;
      if (done) done(item, finished, shardItems);
    } else {
      work.push_back(i);
    }
  }

  // One thread per device, each taking the next field to bake.
  std::atomic<std::size_t> next{0};
  std::mutex reportMutex;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  auto worker = [&](std::size_t d) {
    try {
      auto backend = makeBakeBackend(options.sampler, devices[d]);
      for (std::size_t w = next++; w < work.size() && !stop; w = next++) {
        SceneBakeItem& item = report.items[work[w]];
        const auto bakeStart = Clock::now();
        bool baked = false;
        settleItem(item, meshes[item.objects.front()], options, cache, classes[d], backend.get(),
                   estimators[work[w]].get(), &baked);
        std::lock_guard<std::mutex> lock(reportMutex);
        item.status = baked ? SceneBakeItem::Status::Baked : SceneBakeItem::Status::Cached;
        item.device = backend->deviceName();
        item.seconds = secondsSince(bakeStart);
        ++finished;
        if (done) done(item, finished, shardItems);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(reportMutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  const std::size_t threads = std::min(devices.size(), std::max<std::size_t>(work.size(), 1));
  std::vector<std::thread> pool;
  for (std::size_t d = 1; d < threads; ++d) pool.emplace_back(worker, d);
  worker(0);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  bakeSceneSelfOcclusion(plan, options, cache, devices.front(), classes.front(), report);
  report.seconds = secondsSince(start);
  return report;
}

}  // namespace aof
