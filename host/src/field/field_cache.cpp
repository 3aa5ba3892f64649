#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>
#include "util/log.h"
#include <aof/opencl_device.h>
#include "bake/bake_settings_table.h"
#include "util/atomic_file.h"
#include "mesh/shading_vertices.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <xxhash.h>

namespace aof {

namespace detail {
extern const char* const kKernelSource;  // generated from kernels/ at build time
}

namespace {

class Hasher {
 public:
  Hasher() : state_(XXH3_createState()) { XXH3_128bits_reset(state_); }
  ~Hasher() { XXH3_freeState(state_); }
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  void bytes(const void* data, std::size_t size) { XXH3_128bits_update(state_, data, size); }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
  std::string hex() const {
    const XXH128_hash_t h = XXH3_128bits_digest(state_);
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                  static_cast<unsigned long long>(h.low64));
    return out;
  }

 private:
  XXH3_state_t* state_;
};

// What every key holds of the mesh: its content, positions and triangles as read.
void hashMesh(Hasher& h, const Mesh& mesh) {
  h.value(mesh.positions.size());
  h.bytes(mesh.positions.data(), mesh.positions.size() * sizeof(glm::dvec3));
  h.value(mesh.triangles.size());
  h.bytes(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
}

// ... and of what computes: the kernel sources, their build options and the device class.
void hashDevice(Hasher& h, const std::string& deviceClass) {
  h.text(detail::kKernelSource);
  h.text(openClBuildOptions());
  h.text(deviceClass);
}

}  // namespace

std::string bakeKey(const Mesh& mesh, const BakeSettings& settings, const std::string& sampler,
                    const std::string& deviceClass) {
  Hasher h;
  h.text("aofield bake key 1");
  h.value(kFieldFormatVersion);
  hashMesh(h, mesh);
  // Setting by setting (bake_settings_table.h), as the header stores each: no padding bytes.
  forEachBakeSetting(settings, [&](const BakeSettingInfo& info, const auto& member) {
    if (info.inKey) h.value(storedSetting(member));
  });
  h.text(sampler);
  hashDevice(h, deviceClass);
  return h.hex();
}

std::string selfOcclusionKey(const Mesh& mesh, const SelfOcclusionSettings& settings, const std::string& deviceClass) {
  Hasher h;
  h.text("aofield self-occlusion key 2");
  h.value(kSelfFormatVersion);
  hashMesh(h, mesh);
  h.value(settings.coverageFaceSize);
  h.value(settings.offset);
  h.value(settings.nearRadius);
  h.value(settings.cellSize);
  hashDevice(h, deviceClass);
  return h.hex();
}

FieldCache::FieldCache(std::string directory) : directory_(std::move(directory)) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_))
    fail(ErrorKind::Output, directory_, ": cannot create the field cache folder (", error.message(), ")");
}

std::string FieldCache::defaultDirectory() { return defaultCacheDirectory(); }

std::string FieldCache::path(const std::string& key) const { return directory_ + "/" + key + ".aof"; }

std::optional<Field> FieldCache::load(const std::string& key) const {
  const std::string file = path(key);
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return std::nullopt;
  try {
    return readField(file);
  } catch (const Error& e) {
    logWarning(std::string("corrupt cache entry, rebaking: ") + e.what());
    std::filesystem::remove(file, error);
    return std::nullopt;
  }
}

std::optional<Field> FieldCache::load(const std::string& key, const Mesh& mesh, const BakeSettings& settings) const {
  std::optional<Field> field = load(key);
  if (!field) return field;
  BakeSettings stored = bakeSettingsOf(*field);
  // The file records whether levels of detail were made, not whether they were asked for.
  stored.sampling.distanceLevels = settings.sampling.distanceLevels;
  const char* setting = firstDifferentSetting(stored, settings);
  const std::string mismatch = field->meshHash != meshHash(mesh) ? "another mesh"
                               : setting ? std::string("another ") + setting
                                         : std::string();
  if (mismatch.empty()) return field;
  logWarning("cache entry " + path(key) + " holds a field of " + mismatch + " than its key says: removed, rebaking");
  std::error_code error;
  std::filesystem::remove(path(key), error);
  return std::nullopt;
}

void FieldCache::store(const std::string& key, const Field& field) const {
  writeField(path(key), field, PayloadFormat::Float32);
}

std::optional<SelfOcclusion> FieldCache::loadSelf(const std::string& key, const Mesh& mesh) const {
  const std::string file = directory_ + "/" + key + ".aofself";
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return std::nullopt;
  try {
    SelfOcclusion self = readSelfOcclusion(file);
    if (self.meshHash == meshHash(mesh) && self.occlusion.size() == shadingVertices(mesh).positions.size())
      return self;
    logWarning("cache entry " + file + " holds the self-occlusion of another mesh than its key says: removed, rebaking");
  } catch (const Error& e) {
    logWarning(std::string("corrupt cache entry, rebaking: ") + e.what());
  }
  std::filesystem::remove(file, error);
  return std::nullopt;
}

void FieldCache::storeSelf(const std::string& key, const SelfOcclusion& file) const {
  writeSelfOcclusion(directory_ + "/" + key + ".aofself", file);
}

}  // namespace aof
