#include <aof/error.h>
#include <aof/presets.h>

namespace aof {

const std::vector<std::string>& bakePresetNames() {
  static const std::vector<std::string> names{"draft", "default", "high"};
  return names;
}

BakeSettings bakePreset(const std::string& name) {
  BakeSettings settings;  // default
  auto& sampling = settings.sampling;
  // Values and why: docs/BENCHMARKS.md (the sweep's Pareto front).
  if (name == "draft") {
    settings.faceSize = 8;
    sampling.radialSamples = 6;
    sampling.coverageFaceSize = 24;  // 16 left the drafts rough (sphere roughness 0.067 against 0.033)
    sampling.simplifyTriangles = 500;
    sampling.filterWidth = 0.5f;  // an 8 x 8 face's texels are wide enough to hide texel seams
  } else if (name == "high") {
    settings.faceSize = 24;
    sampling.supersampling = 2;  // the filter then integrates each texel's area
    sampling.radialSamples = 8;
  } else if (name != "default") {
    fail(ErrorKind::Usage, "unknown preset '", name, "' (draft, default or high)");
  }
  return settings;
}

}  // namespace aof
