#include "bake/bake_settings_table.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

#include "mesh/simplify.h"

namespace aof {

std::string settingFlag(const BakeSettingInfo& info) {
  std::string flag = "--";
  for (const char* c = info.key; *c; ++c) {
    if (std::isupper(static_cast<unsigned char>(*c))) {
      flag += '-';
      flag += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
    } else {
      flag += *c;
    }
  }
  return flag;
}

std::string settingValueProblem(const BakeSettingInfo& info, double value) {
  if (info.kind == SettingKind::Triangles && value == kSimplifyToResolution) return "";
  if (info.kind == SettingKind::Switch || info.kind == SettingKind::Decimater)
    return value == info.low || value == info.high ? "" : "is neither choice";
  std::ostringstream range;
  range << (info.lowOpen ? "(" : "[") << info.low << ", " << info.high << "]";
  // The bounds as a float setting holds them: 1e-4f is below 1e-4.
  const double low = static_cast<float>(info.low), high = static_cast<float>(info.high);
  const bool inRange = std::isfinite(value) && (info.lowOpen ? value > low : value >= low) && value <= high;
  if (!inRange) return "is outside " + range.str();
  if ((info.kind == SettingKind::Count || info.kind == SettingKind::Triangles) && value != std::floor(value))
    return "is not a whole number";
  return "";
}

const char* decimaterName(double value) {
  return simplifierName(value == static_cast<double>(Simplifier::OpenMesh) ? Simplifier::OpenMesh
                                                                           : Simplifier::MeshOptimizer);
}

double decimaterValue(const std::string& name) {
  for (const Simplifier s : {Simplifier::OpenMesh, Simplifier::MeshOptimizer})
    if (name == simplifierName(s)) return static_cast<double>(s);
  return -1.0;
}

BakeSettings bakeSettingsOf(const Field& field) {
  BakeSettings settings;
  settings.faceSize = field.faceSize;
  settings.rFar = field.rFar;
  settings.rNear = field.rNear;
  settings.p = field.p;
  settings.sampling = field.bake;
  return settings;
}

std::vector<double> settingNumbers(const BakeSettings& settings) {
  std::vector<double> values;
  values.reserve(kBakeSettingCount);
  forEachBakeSetting(settings, [&](const BakeSettingInfo&, const auto& member) { values.push_back(settingNumber(member)); });
  return values;
}

const char* firstDifferentSetting(const BakeSettings& a, const BakeSettings& b) {
  const std::vector<double> first = settingNumbers(a), second = settingNumbers(b);
  for (std::size_t k = 0; k < kBakeSettingCount; ++k)
    if (kBakeSettings[k].inKey && first[k] != second[k]) return kBakeSettings[k].key;
  return nullptr;
}

}  // namespace aof
