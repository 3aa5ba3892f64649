// The Embree peer for the OpenCL depth cubes (issue 12): the same sample points and the same
// fit, with Omega and Upsilon from Embree rays through every depth-cube texel centre, written
// as fast as Embree allows: per sample point, 16-ray packets over 4 x 4 texel tiles of one
// cube face (one origin, neighbouring directions: coherent), rtcOccluded16 with the coherent
// context flag, one worker per core. The scene is built for speed (no robust flag, high
// build quality): this is the strongest CPU ray caster the project knows how to write, the
// peer every "x faster than Embree" is measured against.
#include <aof/bake.h>
#include <aof/error.h>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace aof {
namespace {

constexpr int kMaxPacket = 16;

// One packet's rays: the directions of the texel centres of a tile (4 x 4 for 16 rays, 4 x 2
// for 8) and their texels.
struct RayTile {
  alignas(64) float dirX[kMaxPacket], dirY[kMaxPacket], dirZ[kMaxPacket];
  alignas(64) int valid[kMaxPacket];  // -1 for a texel of the tile, 0 past the face's edge
  std::uint32_t texel[kMaxPacket];
};

std::vector<RayTile> makeRayTiles(const CubeTexelTable& table, int packet) {
  const std::uint32_t size = table.faceSize;
  const std::uint32_t tileWidth = 4, tileHeight = packet / 4;
  const std::uint32_t tileColumns = (size + tileWidth - 1) / tileWidth, tileRows = (size + tileHeight - 1) / tileHeight;
  std::vector<RayTile> tiles;
  tiles.reserve(6u * tileColumns * tileRows);
  for (std::uint32_t face = 0; face < 6; ++face)
    for (std::uint32_t tileRow = 0; tileRow < tileRows; ++tileRow)
      for (std::uint32_t tileColumn = 0; tileColumn < tileColumns; ++tileColumn) {
        RayTile tile{};
        for (int k = 0; k < packet; ++k) {
          const std::uint32_t column = tileColumn * tileWidth + k % tileWidth;
          const std::uint32_t row = tileRow * tileHeight + k / tileWidth;
          const bool inside = column < size && row < size;
          const std::uint32_t texel = face * size * size + std::min(row, size - 1) * size + std::min(column, size - 1);
          tile.valid[k] = inside ? -1 : 0;
          tile.texel[k] = texel;
          tile.dirX[k] = static_cast<float>(table.centreDirection[texel].x);
          tile.dirY[k] = static_cast<float>(table.centreDirection[texel].y);
          tile.dirZ[k] = static_cast<float>(table.centreDirection[texel].z);
        }
        tiles.push_back(tile);
      }
  return tiles;
}

class EmbreePacketBackend final : public BakeBackend {
 public:
  explicit EmbreePacketBackend(int packet) : packet_(packet) {
    if (packet != 8 && packet != 16) fail(ErrorKind::Usage, "Embree packets of ", packet, " rays (8 or 16)");
    device_ = rtcNewDevice(nullptr);
    if (!device_) fail(ErrorKind::Device, "Embree: cannot create a device (error ", rtcGetDeviceError(nullptr), ")");
  }
  ~EmbreePacketBackend() override {
    for (RTCScene scene : scenes_) rtcReleaseScene(scene);
    rtcReleaseDevice(device_);
  }

  std::string deviceName() const override {
    return "Embree 3 ray packets of " + std::to_string(packet_) + " (CPU, " +
           std::to_string(std::thread::hardware_concurrency()) + " threads)";
  }

  void setOccluderLevels(const std::vector<OccluderGeometry>& levels, const CubeTexelTable& table) override {
    for (RTCScene scene : scenes_) rtcReleaseScene(scene);
    scenes_.clear();
    for (const OccluderGeometry& level : levels) scenes_.push_back(buildScene(level));
    table_ = table;
    tiles_ = makeRayTiles(table, packet_);
  }

  void computeCoverage(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                       std::vector<double>& coverage, bool, const PointsDone& pointsDone) override {
    traceAll(points, levels, {}, coverage, pointsDone);
  }

  void computeHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                 std::vector<double>& coverage, const PointsDone& pointsDone) override {
    traceAll(points, {}, normals, coverage, pointsDone);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    fitTexelsReference(problem, models);
  }

 private:
  // normals: empty, or 3 per point: only the hemisphere around each counts (its rays only).
  void traceAll(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                const std::vector<double>& normals, std::vector<double>& coverage, const PointsDone& pointsDone) {
    const std::size_t count = points.size() / 4;
    coverage.assign(4 * count, 0.0);
    // Points are handed out in small chunks: near points cost more than far ones.
    constexpr std::size_t kChunk = 16;
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);  // Embree wants these on every tracing thread
      _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      for (std::size_t begin; (begin = next.fetch_add(kChunk)) < count;) {
        for (std::size_t i = begin; i < std::min(begin + kChunk, count); ++i) {
          RTCScene scene = scenes_[levels.empty() ? 0 : levels[i]];
          const double* normal = normals.empty() ? nullptr : &normals[3 * i];
          if (packet_ == 16)
            tracePoint<RTCRay16, 16>(scene, &points[4 * i], normal, context, &coverage[4 * i]);
          else
            tracePoint<RTCRay8, 8>(scene, &points[4 * i], normal, context, &coverage[4 * i]);
        }
      }
    };
    const unsigned threads = std::max(1u, std::min(std::thread::hardware_concurrency(), 64u));
    std::vector<std::thread> workers;
    for (unsigned t = 1; t < threads; ++t) workers.emplace_back(worker);
    worker();
    for (auto& w : workers) w.join();
    if (pointsDone) pointsDone(count);
  }

  static void occluded(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRay16& rays) {
    rtcOccluded16(valid, scene, &context, &rays);
  }
  static void occluded(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRay8& rays) {
    rtcOccluded8(valid, scene, &context, &rays);
  }

  template <typename Packet, int kPacket>
  void tracePoint(RTCScene scene, const double* point, const double* normal, RTCIntersectContext& context,
                  double* out) const {
    alignas(64) Packet rays;
    const float ox = static_cast<float>(point[0]), oy = static_cast<float>(point[1]), oz = static_cast<float>(point[2]);
    for (int k = 0; k < kPacket; ++k) {
      rays.org_x[k] = ox;
      rays.org_y[k] = oy;
      rays.org_z[k] = oz;
      // Self-occlusion's points lie on the surface, 1e-4 bounding radii off it: at a concave
      // crease in the plane of the crease's other face, which a ray from t = 0 meets at once
      // (half the hemisphere read as covered; the kernel drops such a face as edge-on). The
      // ground truth's start, 1e-6 bounding radii out, ignores it too.
      rays.tnear[k] = normal ? 1e-6f : 0.0f;
      rays.time[k] = 0.0f;
      rays.mask[k] = 0xFFFFFFFFu;
      rays.id[k] = static_cast<unsigned>(k);
      rays.flags[k] = 0;
    }
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    alignas(64) int hemisphereValid[kMaxPacket];
    for (const RayTile& tile : tiles_) {
      const int* valid = tile.valid;
      if (normal) {  // the texels of the tile in the hemisphere; none: no packet
        bool any = false;
        for (int k = 0; k < kPacket; ++k) {
          const std::uint32_t texel = tile.texel[k];
          const bool above = glm::dot(glm::dvec3(normal[0], normal[1], normal[2]), table_.centreDirection[texel]) > 0.0;
          hemisphereValid[k] = tile.valid[k] && above ? -1 : 0;
          any = any || hemisphereValid[k];
        }
        if (!any) continue;
        valid = hemisphereValid;
      }
      std::copy(tile.dirX, tile.dirX + kPacket, rays.dir_x);
      std::copy(tile.dirY, tile.dirY + kPacket, rays.dir_y);
      std::copy(tile.dirZ, tile.dirZ + kPacket, rays.dir_z);
      std::fill(rays.tfar, rays.tfar + kPacket, std::numeric_limits<float>::infinity());
      occluded(valid, scene, context, rays);
      for (int k = 0; k < kPacket; ++k) {
        if (!(valid[k] && rays.tfar[k] < 0.0f)) continue;  // Embree sets tfar to -inf on a hit
        const std::uint32_t texel = tile.texel[k];
        const double solidAngle = table_.solidAngle[texel];
        sum[0] += solidAngle;
        for (int c = 0; c < 3; ++c) sum[1 + c] += solidAngle * table_.meanDirection[texel][c];
      }
    }
    std::copy(sum, sum + 4, out);
  }

  int packet_;
  RTCScene buildScene(const OccluderGeometry& occluder) const {
    RTCScene scene = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), occluder.positions.size()));
    for (std::size_t v = 0; v < occluder.positions.size(); ++v)
      for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(occluder.positions[v][k]);
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), occluder.triangles.size()));
    for (std::size_t t = 0; t < occluder.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = occluder.triangles[t][k];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) fail(ErrorKind::Device, "Embree: scene build failed");
    return scene;
  }

  RTCDevice device_ = nullptr;
  std::vector<RTCScene> scenes_;  // per level
  CubeTexelTable table_;
  std::vector<RayTile> tiles_;
};

}  // namespace

std::unique_ptr<BakeBackend> makeEmbreeBackend(int packetRays) {
  return std::make_unique<EmbreePacketBackend>(packetRays);
}

}  // namespace aof
