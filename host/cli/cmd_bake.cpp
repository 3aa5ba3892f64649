#include <aof/error.h>
#include <aof/field_io.h>
#include <aof/log.h>
#include <aof/simplify.h>

#include <chrono>
#include <iostream>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "commands.h"

namespace aof {
namespace {

std::string humanBytes(double bytes) {
  const char* units[] = {"B", "KB", "MB", "GB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 3) bytes /= 1000.0, ++unit;
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
  return text;
}

// A one-line progress bar on a terminal (stderr), updated at most ten times a second.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(std::string label)
      : label_(std::move(label)), enabled_(!isQuiet() && isatty(STDERR_FILENO)) {}
  ~ProgressDisplay() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }
  void operator()(std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100) && done < total) return;
    last_ = now;
    shown_ = true;
    const double fraction = total ? static_cast<double>(done) / total : 1.0;
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% (%llu/%llu sample points)", label_.c_str(), filled,
                 "==============================", width - filled, "", 100.0 * fraction,
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

std::string bakeSummary(const std::string& source, const std::string& output, const BakeStats& stats,
                        std::uint64_t fileBytes) {
  char line[1024];
  std::snprintf(line, sizeof line,
                "baked %s on %s: %u texels (%u fine), %llu sample points, %llu triangles, %.2f s (coverage %.2f s, fit "
                "%.2f s), %s -> %s, peak memory %s",
                std::filesystem::path(source).filename().string().c_str(), stats.device.c_str(), stats.storedTexels,
                stats.fineTexels, static_cast<unsigned long long>(stats.samplePoints),
                static_cast<unsigned long long>(stats.triangles), stats.seconds, stats.coverageSeconds,
                stats.fitSeconds, humanBytes(fileBytes).c_str(), output.c_str(),
                humanBytes(static_cast<double>(peakMemoryBytes())).c_str());
  return line;
}

void runBake(const BakeCommand& command) {
  command.settings.validate();
  const Mesh mesh = loadMesh(command.mesh);
  auto backend = command.backend == "reference" ? makeReferenceBackend()
                 : command.backend == "embree"  ? makeEmbreeBackend()
                                                : makeOpenClBackend(command.device);
  BakeStats stats;
  Field field;
  {
    ProgressDisplay progress("bake " + std::filesystem::path(command.mesh).filename().string());
    field = bakeField(mesh, command.settings, *backend, &stats, std::ref(progress));
  }
  writeField(command.output, field, command.fp16 ? PayloadFormat::Float16 : PayloadFormat::Float32);
  const std::uint64_t fileBytes = std::filesystem::file_size(command.output);
  logInfo(bakeSummary(command.mesh, command.output, stats, fileBytes));
  if (command.json) {
    const auto& s = command.settings;
    const nlohmann::json report = {
        {"mesh", command.mesh},
        {"output", command.output},
        {"preset", command.preset},
        {"sampler", command.backend},
        {"device", stats.device},
        {"settings",
         {{"faceSize", s.faceSize},
          {"supersampling", s.sampling.supersampling},
          {"radialSamples", s.sampling.radialSamples},
          {"depthCube", s.sampling.coverageFaceSize},
          {"simplifyTriangles", s.sampling.simplifyTriangles},
          {"simplifier", simplifierName(s.sampling.simplifier)},
          {"fp16", command.fp16},
          {"rFar", s.rFar},
          {"rNear", s.rNear}}},
        {"meshTriangles", mesh.triangles.size()},
        {"bakedTriangles", stats.triangles},
        {"samplePoints", stats.samplePoints},
        {"seconds", stats.seconds},
        {"simplifySeconds", stats.simplifySeconds},
        {"coverageSeconds", stats.coverageSeconds},
        {"fitSeconds", stats.fitSeconds},
        {"fileBytes", fileBytes},
        {"peakMemoryBytes", peakMemoryBytes()}};
    std::cout << report.dump(2) << "\n";
  }
  if (stats.emptyTexels == stats.storedTexels)
    logWarning(command.mesh + ": no sample point saw the occluder; the field is empty");
}

}  // namespace aof
