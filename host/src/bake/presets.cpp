#include <aof/error.h>
#include <aof/presets.h>

#include "bake/bake_settings_table.h"

#include <algorithm>

namespace aof {

const std::vector<std::string>& bakePresetNames() {
  static const std::vector<std::string> names{"draft", "default", "high"};
  return names;
}

BakeSettings bakePreset(const std::string& name) {
  const auto& names = bakePresetNames();
  const auto at = std::find(names.begin(), names.end(), name);
  if (at == names.end()) fail(ErrorKind::Usage, "unknown preset '", name, "' (draft, default or high)");
  const std::size_t preset = static_cast<std::size_t>(at - names.begin());
  BakeSettings settings;  // every member is set from the table's column
  forEachBakeSetting(settings, [&](const BakeSettingInfo& info, auto& member) {
    setSettingNumber(member, info.presets[preset]);
  });
  return settings;
}

}  // namespace aof
