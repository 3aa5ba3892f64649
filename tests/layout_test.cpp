// The library's layers (README, "Layout"): each folder of host/src is one stage of the method
// and includes only the stages before it, and the installed headers include no internal one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kStages{"base", "util", "mesh", "frame", "bake", "field", "verify", "scene"};

// The stage each public header belongs to (the core types are below every stage).
const std::map<std::string, std::string> kPublicStages{
    {"error.h", "base"},         {"mesh.h", "base"},           {"field.h", "base"},
    {"field_frame.h", "frame"},  {"cube_map.h", "frame"},      {"bake.h", "bake"},
    {"presets.h", "bake"},       {"self_occlusion.h", "bake"}, {"opencl_device.h", "bake"},
    {"field_io.h", "field"},     {"self_io.h", "field"},       {"field_cache.h", "field"},
    {"field_evaluator.h", "field"}, {"accuracy.h", "verify"},  {"ground_truth.h", "verify"},
    {"receiver_sets.h", "verify"}, {"points_csv.h", "verify"}, {"scene.h", "scene"},
    {"scene_plan.h", "scene"},   {"prepared_scene.h", "scene"}, {"batch.h", "scene"},
    {"scene_receivers.h", "scene"}, {"scene_ground_truth.h", "scene"}};

std::size_t rank(const std::string& stage) {
  for (std::size_t i = 0; i < kStages.size(); ++i)
    if (kStages[i] == stage) return i;
  ADD_FAILURE() << "no stage '" << stage << "'";
  return 0;
}

std::vector<std::string> includes(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = text.str();
  std::vector<std::string> found;
  static const std::regex include(R"(#include\s+([<"][^>"]+[>"]))");
  for (auto it = std::sregex_iterator(source.begin(), source.end(), include); it != std::sregex_iterator(); ++it)
    found.push_back((*it)[1]);
  return found;
}

// The stage an include names: <aof/x.h> by the table, "stage/x.h" by its folder; empty for
// system and third-party headers and for the kernels' shared headers.
std::string includedStage(const std::string& include, const std::string& from) {
  static const std::regex publicHeader(R"(<aof/([a-z_]+\.h)>)"), internal(R"("([a-z]+)/)");
  std::smatch m;
  if (std::regex_match(include, m, publicHeader)) {
    const auto at = kPublicStages.find(m[1]);
    EXPECT_NE(at, kPublicStages.end()) << from << ": public header " << m[1] << " has no stage in this test";
    return at == kPublicStages.end() ? "base" : at->second;
  }
  if (std::regex_search(include, m, internal) && include.front() == '"') return m[1];
  return "";
}

TEST(Layout, NoIncludeRunsBackUpAStage) {
  const fs::path source = AOF_SOURCE_DIR;
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(source / "host/src")) {
    if (!entry.is_regular_file()) continue;
    const std::string stage = fs::relative(entry.path(), source / "host/src").begin()->string();
    for (const std::string& include : includes(entry.path())) {
      const std::string target = includedStage(include, entry.path().string());
      if (!target.empty())
        EXPECT_LE(rank(target), rank(stage)) << entry.path().lexically_relative(source) << " (" << stage
                                             << ") includes " << include << " (" << target << ")";
    }
    ++files;
  }
  EXPECT_GT(files, 50u);
  for (const auto& entry : fs::directory_iterator(source / "host/include/aof")) {
    const std::string name = entry.path().filename().string();
    ASSERT_TRUE(kPublicStages.count(name)) << "public header " << name << " has no stage in this test";
    for (const std::string& include : includes(entry.path())) {
      EXPECT_NE(include.front(), '"') << name << " is installed and includes the internal " << include;
      const std::string target = includedStage(include, name);
      if (!target.empty()) EXPECT_LE(rank(target), rank(kPublicStages.at(name))) << name << " includes " << include;
    }
  }
}

}  // namespace
