#include "fuzz_targets.h"

#include <aof/error.h>
#include <aof/field_io.h>
#include <aof/self_io.h>
#include <aof/mesh.h>
#include <aof/points_csv.h>
#include <aof/scene.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace aof::fuzz {
namespace {

// Readers that take a path get the bytes through a private temporary file.
class TemporaryFile {
 public:
  TemporaryFile(const std::uint8_t* data, std::size_t size, const std::string& extension) {
    path_ = (std::filesystem::temp_directory_path() / ("aof-fuzz-" + std::to_string(::getpid()) + extension)).string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~TemporaryFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

int selfReader(const std::uint8_t* data, std::size_t size) {
  try {
    const SelfOcclusion self = decodeSelfOcclusion(std::vector<std::uint8_t>(data, data + size), "fuzz.aofself");
    // anything accepted re-encodes to the same bytes (unorm16 values, no other freedom)
    if (encodeSelfOcclusion(self) != std::vector<std::uint8_t>(data, data + size)) __builtin_trap();
  } catch (const Error&) {
  }
  return 0;
}

int fieldReader(const std::uint8_t* data, std::size_t size) {
  try {
    const Field field = decodeField(std::vector<std::uint8_t>(data, data + size), "fuzz.aof");
    (void)encodeField(field, PayloadFormat::Float32);  // anything accepted must re-encode
  } catch (const Error&) {
  }
  return 0;
}

int sceneParser(const std::uint8_t* data, std::size_t size) {
  try {
    (void)parseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const Error&) {
  }
  return 0;
}

int gltfScene(const std::uint8_t* data, std::size_t size) {
  try {
    Scene scene = parseGltfScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.glb");
    (void)loadSceneMeshes(scene);
  } catch (const Error&) {
  }
  return 0;
}

int pointsCsv(const std::uint8_t* data, std::size_t size) {
  const TemporaryFile file(data, size, ".csv");
  try {
    PointsCsvReader reader(file.path());
    ReceiverPoint point;
    while (reader.next(point)) {
    }
  } catch (const Error&) {
  }
  return 0;
}

int meshLoader(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const extensions[] = {".obj", ".ply", ".stl", ".off"};
  const TemporaryFile file(data + 1, size - 1, extensions[data[0] % 4]);
  try {
    (void)loadMesh(file.path());
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace aof::fuzz
