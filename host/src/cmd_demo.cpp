// The main job on an embedded default: bake the built-in demo occluders and show what the
// fields predict under each of them.
#include <aof/error.h>
#include <aof/evaluate.h>
#include <aof/field_io.h>
#include <aof/log.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"

namespace aof {

void runDemo(const std::string& outputDirectory, const std::string& device) {
  std::error_code error;
  std::filesystem::create_directories(outputDirectory, error);
  if (error) fail(ErrorKind::Output, outputDirectory, ": cannot create folder (", error.message(), ")");
  const char* occluders[] = {"builtin:sphere", "builtin:torus", "builtin:box"};
  auto backend = makeOpenClBackend(device);
  std::printf("AO under each demo occluder (receiver facing up, at height h below its lowest point):\n");
  std::printf("  %-16s %8s %8s %8s %8s\n", "occluder", "h=0.05", "h=0.25", "h=1", "h=4");
  for (const char* source : occluders) {
    const Mesh mesh = loadMesh(source);
    BakeStats stats;
    const Field field = bakeField(mesh, BakeSettings{}, *backend, &stats);
    const std::string name = std::string(source).substr(8);
    const std::string path = (std::filesystem::path(outputDirectory) / (name + ".aof")).string();
    writeField(path, field, PayloadFormat::Float16);
    logInfo(bakeSummary(source, path, stats, std::filesystem::file_size(path)));
    const FieldEvaluator evaluator(readField(path));
    double lowest = INFINITY;
    for (const auto& p : mesh.positions) lowest = std::min(lowest, p.y);
    std::printf("  %-16s", name.c_str());
    for (double h : {0.05, 0.25, 1.0, 4.0})
      std::printf(" %8.4f", evaluator.occlusion({0.0, lowest - h, 0.0}, {0.0, 1.0, 0.0}));
    std::printf("\n");
  }
  std::printf("fields written to %s/\n", outputDirectory.c_str());
}

}  // namespace aof
