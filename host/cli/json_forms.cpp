#include "json_forms.h"

#include "bake/bake_settings_table.h"
#include "mesh/simplify.h"

namespace aof {

nlohmann::ordered_json statsJson(const ErrorStats& s) {
  return {{"points", s.count}, {"meanReferenceAo", s.meanReference}, {"mae", s.mae}, {"rmse", s.rmse}, {"p95", s.p95},
          {"max", s.max}, {"bias", s.bias}};
}

nlohmann::ordered_json bakeSettingsJson(const BakeSettings& settings, bool onlyKey) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  forEachBakeSetting(settings, [&](const BakeSettingInfo& info, const auto& member) {
    if (onlyKey && !info.inKey) return;
    const double value = settingNumber(member);
    switch (info.kind) {
      case SettingKind::Switch: out[info.key] = value != 0; break;
      case SettingKind::Decimater: out[info.key] = decimaterName(value); break;
      case SettingKind::Triangles:
        if (value == kSimplifyToResolution) {
          out[info.key] = "auto";
          break;
        }
        [[fallthrough]];
      case SettingKind::Count: out[info.key] = static_cast<std::uint64_t>(value); break;
      case SettingKind::Real: out[info.key] = value; break;
    }
  });
  return out;
}

}  // namespace aof
