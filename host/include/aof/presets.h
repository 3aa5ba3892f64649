// Named bake settings, picked from the measured speed/accuracy front (docs/BENCHMARKS.md,
// bench/sweep.py). BakeSettings{} is the `default` preset.
#pragma once

#include <string>
#include <vector>

#include <aof/bake.h>

namespace aof {

// draft, default or high; anything else is a usage error listing the names.
BakeSettings bakePreset(const std::string& name);
const std::vector<std::string>& bakePresetNames();

}  // namespace aof
