// Replays the checked-in fuzz corpus (and anything fuzzing added to it) through the fuzz
// targets: every input must be parsed or rejected with aof::Error, never crash or throw
// anything else (under scripts/sanitize.sh, never touch memory it should not).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_targets.h"

namespace aof {
namespace {

void replay(const char* name, int (*target)(const std::uint8_t*, std::size_t)) {
  const std::filesystem::path folder = std::filesystem::path(AOF_SOURCE_DIR) / "fuzz" / "corpus" / name;
  std::size_t inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())) << entry.path();
    ++inputs;
  }
  EXPECT_GT(inputs, 0u) << "empty corpus " << folder;
}

TEST(FuzzCorpus, FieldReader) { replay("field", fuzz::fieldReader); }
TEST(FuzzCorpus, SelfReader) { replay("self", fuzz::selfReader); }
TEST(FuzzCorpus, SceneParser) { replay("scene", fuzz::sceneParser); }
TEST(FuzzCorpus, GltfScene) { replay("gltf", fuzz::gltfScene); }
TEST(FuzzCorpus, PointsCsv) { replay("points", fuzz::pointsCsv); }
TEST(FuzzCorpus, MeshLoader) { replay("mesh", fuzz::meshLoader); }

}  // namespace
}  // namespace aof
