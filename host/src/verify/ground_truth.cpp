#include <aof/error.h>
#include <aof/ground_truth.h>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace aof {

struct RayTracedOccluder::Scene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Scene() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayTracedOccluder::RayTracedOccluder(const Mesh& mesh) : scene_(std::make_unique<Scene>()) {
  const MeshBounds box = meshBounds(mesh);
  offset_ = box.centre();
  radius_ = std::max(0.5 * glm::length(box.size()), 1e-300);
  scene_->device = rtcNewDevice("threads=1");
  if (!scene_->device)
    fail(ErrorKind::Device, "Embree: cannot create a device (error ", rtcGetDeviceError(nullptr), ")");
  scene_->scene = rtcNewScene(scene_->device);
  rtcSetSceneFlags(scene_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(scene_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.positions.size()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::dvec3 p = mesh.positions[i] - offset_;  // recentred: float keeps its precision
    vertices[3 * i] = static_cast<float>(p.x);
    vertices[3 * i + 1] = static_cast<float>(p.y);
    vertices[3 * i + 2] = static_cast<float>(p.z);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = mesh.triangles[t][k];
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_->scene);
  if (rtcGetDeviceError(scene_->device) != RTC_ERROR_NONE)
    fail(ErrorKind::Device, mesh.source, ": Embree scene build failed");
}

RayTracedOccluder::~RayTracedOccluder() = default;

bool RayTracedOccluder::occluded(const glm::dvec3& origin, const glm::dvec3& direction) const {
  // Embree wants denormals flushed on every tracing thread.
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  const glm::dvec3 o = origin - offset_;
  ray.org_x = static_cast<float>(o.x);
  ray.org_y = static_cast<float>(o.y);
  ray.org_z = static_cast<float>(o.z);
  ray.dir_x = static_cast<float>(direction.x);
  ray.dir_y = static_cast<float>(direction.y);
  ray.dir_z = static_cast<float>(direction.z);
  ray.tnear = static_cast<float>(1e-6 * radius_);  // receivers lie off the occluder
  ray.tfar = std::numeric_limits<float>::infinity();
  ray.mask = 0xFFFFFFFFu;
  rtcOccluded1(scene_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

double RayTracedOccluder::ambientOcclusion(const glm::dvec3& point, const glm::dvec3& normal, int rays,
                                           std::uint64_t seed) const {
  return cosineCoverage(normal, rays, seed, [&](const glm::dvec3& direction) { return occluded(point, direction); });
}

SolidAngle RayTracedOccluder::solidAngle(const glm::dvec3& point, int rays, std::uint64_t seed) const {
  SolidAngle result;
  sphereCoverage(
      rays, seed, [&](const glm::dvec3& direction) { return occluded(point, direction); }, result.Omega,
      result.Upsilon);
  return result;
}

}  // namespace aof
