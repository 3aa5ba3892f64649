#include "test_support.h"

#include <aof/bake.h>
#include <aof/mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace aof::test {

Mesh parallelPlates() {
  Mesh plates;
  plates.source = "plates";
  for (const double z : {0.0, 0.5}) {
    const auto base = static_cast<std::uint32_t>(plates.positions.size());
    plates.positions.insert(plates.positions.end(), {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}});
    plates.triangles.push_back({base, base + 1, base + 2});
    plates.triangles.push_back({base, base + 2, base + 3});
  }
  return plates;
}

Mesh hemisphericalBowl(int rings, int segments) {
  constexpr double kPi = 3.141592653589793;
  Mesh mesh;
  mesh.source = "bowl";
  mesh.positions.push_back({0, 0, -1});
  for (int i = 1; i <= rings; ++i) {
    const double polar = 0.5 * kPi * i / rings;  // from the bottom to the rim
    for (int j = 0; j < segments; ++j) {
      const double azimuth = 2 * kPi * j / segments;
      mesh.positions.push_back({std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), -std::cos(polar)});
    }
  }
  auto at = [&](int ring, int j) { return std::uint32_t(1 + (ring - 1) * segments + (j % segments)); };
  for (int j = 0; j < segments; ++j) mesh.triangles.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return mesh;
}

BakeBackend& openCl() {
  static std::unique_ptr<BakeBackend> backend = makeOpenClBackend("");
  return *backend;
}

FitProblem oneTexelFit(const std::vector<double>& points, const std::vector<double>& coverage, double rMin,
                       double rMax, bool extendedModel) {
  FitProblem problem;
  problem.radialCount = static_cast<std::uint32_t>(points.size() / 4);
  problem.extendedModel = extendedModel;
  problem.points = &points;
  problem.coverage = &coverage;
  problem.tasks.push_back({0, 1, rMin, rMax, rMin});
  problem.fineIndex = {0};
  problem.fineWeight = {1.0};
  return problem;
}

std::string sharedMesh(const std::string& name) {
  const std::string path = std::string(AOF_SHARED_MESHES) + "/" + name;
  if (!std::filesystem::exists(path)) ADD_FAILURE() << "test mesh missing: " << path;
  return path;
}

std::string testData(const std::string& name) { return std::string(AOF_TEST_DATA) + "/" + name; }

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "aof-test-XXXXXX").string();
  root_ = mkdtemp(pattern.data());
}
TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(root_, ignored);
}
std::string TempDir::path(const std::string& name) const { return root_ + "/" + name; }

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string aofCommandLine(const std::string& arguments) { return std::string(AOF_CLI_PATH) + " " + arguments; }

CommandResult runAof(const std::string& arguments, const std::string& environment) {
  TempDir dir;
  const std::string command = environment + " " + std::string(AOF_CLI_PATH) + " " + arguments + " >" + dir.path("out") +
                              " 2>" + dir.path("err");
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = readText(dir.path("out"));
  result.err = readText(dir.path("err"));
  return result;
}

}  // namespace aof::test
