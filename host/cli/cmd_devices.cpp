#include <aof/opencl_device.h>

#include <cstdio>

#include "commands.h"

namespace aof {

void runDevices() {
  const auto devices = listOpenClDevices();
  if (devices.empty()) {
    std::printf("%s\n", noOpenClDeviceMessage().c_str());
    return;
  }
  std::string platform;
  for (const auto& d : devices) {
    if (d.platform != platform) std::printf("%s\n", (platform = d.platform).c_str());
    std::printf("  %-11s %s (%s, %u compute units, %.1f GB)\n", d.type.c_str(), d.name.c_str(), d.version.c_str(),
                d.computeUnits, d.globalMemoryBytes / 1e9);
  }
  const auto chosen = selectOpenClDevice("");
  std::printf("default: %s: %s\n", chosen.platform.c_str(), chosen.name.c_str());
}

}  // namespace aof
