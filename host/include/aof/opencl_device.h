// OpenCL devices: listing, selection by name or type, and one program build per device per
// process with fixed options (PoCL compiles a variant per option string and local size).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace aof {

struct DeviceDescription {
  std::string platform, name, type, version;
  unsigned computeUnits = 0;
  unsigned long long globalMemoryBytes = 0;
};

// Every device on every platform; empty (not an error) when no OpenCL ICD is installed.
std::vector<DeviceDescription> listOpenClDevices();

// Why no OpenCL device was found, in one line: no driver, or what keeps an installed PoCL
// from starting or from listing a device (POCL_DEVICES naming none; no writable cache folder).
std::string noOpenClDeviceMessage();

// Selects by `spec`: "" means the AOF_DEVICE environment variable, else the default (first
// GPU, then accelerator, then CPU). A spec is a type ("gpu", "cpu", "accelerator") or a
// case-insensitive substring of "platform: device", or "#N", the Nth device of
// listOpenClDevices() (which tells identical devices apart). Throws aof::Error (Device) when nothing
// matches, listing what exists.
DeviceDescription selectOpenClDevice(const std::string& spec);

// "platform: device (version)" of the device `spec` selects: what makes two devices give
// identical fields (part of the field cache's key).
std::string openClDeviceClass(const std::string& spec);

// The options every program is built with (part of the field cache's key).
const char* openClBuildOptions();

// Translates an OpenCL error code to its name (CL_OUT_OF_RESOURCES, ...).
const char* openClErrorName(int code);

}  // namespace aof
