#include "bake/opencl/opencl.h"

#include <aof/error.h>
#include "util/kernel_math.h"
#include "util/log.h"
#include <aof/opencl_device.h>
#include "util/atomic_file.h"
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>

#include <xxhash.h>

namespace aof {
namespace detail {
extern const char* const kKernelSource;
}

namespace {

// Fixed for every device: one build (and one PoCL cache entry) per device. Constants are
// float so the kernels stay single precision on devices without fp64.
constexpr const char* kBuildOptions = "-cl-std=CL1.2 -cl-single-precision-constant";

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string typeName(cl_device_type type) {
  if (type & CL_DEVICE_TYPE_GPU) return "gpu";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  if (type & CL_DEVICE_TYPE_CPU) return "cpu";
  return "other";
}

struct FoundDevice {
  DeviceDescription description;
  cl::Device device;
};

// PoCL 3.1 aborts on an assertion (pocl_cache_init_topdir) when POCL_CACHE_DIR is set but
// empty: it is treated as unset, once, before the first OpenCL call.
void guardPoclEnvironment() {
  static const bool guarded = [] {
    if (const char* dir = std::getenv("POCL_CACHE_DIR"); dir && *dir == '\0') ::unsetenv("POCL_CACHE_DIR");
    return true;
  }();
  (void)guarded;
}

// The folder PoCL keeps its kernel cache under when it cannot be created or written (empty
// when it can): POCL_CACHE_DIR, else XDG_CACHE_HOME, else HOME/.cache.
std::string unwritableCacheFolder() {
  std::string folder;
  if (const char* dir = std::getenv("POCL_CACHE_DIR"); dir && *dir) folder = dir;
  else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) folder = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) folder = std::string(home) + "/.cache";
  else return "(none: neither HOME nor XDG_CACHE_HOME is set)";
  // what PoCL itself does first (only asked once no device was found)
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  return !error && ::access(folder.c_str(), W_OK) == 0 ? "" : folder;
}

std::vector<FoundDevice> allDevices() {
  guardPoclEnvironment();
  std::vector<FoundDevice> found;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return found;  // no ICD installed, or none loads: no devices
  }
  for (auto& platform : platforms) {
    std::vector<cl::Device> devices;
    try {
      platform.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;
    }
    for (auto& device : devices) {
      FoundDevice d;
      d.device = device;
      d.description.platform = platform.getInfo<CL_PLATFORM_NAME>();
      d.description.name = device.getInfo<CL_DEVICE_NAME>();
      d.description.type = typeName(device.getInfo<CL_DEVICE_TYPE>());
      d.description.version = device.getInfo<CL_DEVICE_VERSION>();
      d.description.computeUnits = device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
      d.description.globalMemoryBytes = device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
      found.push_back(d);
    }
  }
  return found;
}

}  // namespace

std::string noOpenClDeviceMessage() {
  std::string message = "no OpenCL platform found (install an OpenCL driver, e.g. pocl-opencl-icd)";
  if (const char* selected = std::getenv("POCL_DEVICES"); selected && *selected)
    message += "; POCL_DEVICES='" + std::string(selected) + "' may name no device PoCL has (pthread, basic)";
  if (const std::string folder = unwritableCacheFolder(); !folder.empty())
    message += "; PoCL needs a writable cache folder and " + folder + " is not (set POCL_CACHE_DIR)";
  return message;
}

namespace {

FoundDevice findDevice(const std::string& requested) {
  std::string spec = requested;
  if (spec.empty()) {
    const char* env = std::getenv("AOF_DEVICE");
    spec = env ? env : "";
  }
  const auto devices = allDevices();
  if (devices.empty()) fail(ErrorKind::Device, noOpenClDeviceMessage());
  if (spec.empty() || lower(spec) == "default") {
    for (const char* type : {"gpu", "accelerator", "cpu"})
      for (const auto& d : devices)
        if (d.description.type == type) return d;
    return devices.front();
  }
  if (spec[0] == '#') {  // by position in `aof devices` order: tells identical devices apart
    std::uint64_t index = 0;
    const char* digits = spec.c_str() + 1;
    char* end = nullptr;
    index = std::strtoull(digits, &end, 10);
    if (end == digits || *end != '\0' || index >= devices.size())
      fail(ErrorKind::Device, "no OpenCL device ", spec, " (", devices.size(), " devices)");
    return devices[index];
  }
  const std::string wanted = lower(spec);
  for (const auto& d : devices)
    if (d.description.type == wanted) return d;
  for (const auto& d : devices)
    if (lower(d.description.platform + ": " + d.description.name).find(wanted) != std::string::npos) return d;
  std::ostringstream available;
  for (const auto& d : devices)
    available << (available.tellp() > 0 ? "; " : "") << d.description.platform << ": " << d.description.name;
  fail(ErrorKind::Device, "no OpenCL device matches '", spec, "' (available: ", available.str(), ")");
}

// One work-item per sample point on CPUs (PoCL runs work-items one after another: private
// bits, no atomics), one work-group per point elsewhere. AOF_COVERAGE_LAYOUT=item or group
// overrides it: the tests run both layouts on the CI's CPU device.
bool pointPerWorkItem(const DeviceDescription& device) {
  if (const char* layout = std::getenv("AOF_COVERAGE_LAYOUT"); layout && *layout) {
    if (std::string(layout) == "item") return true;
    if (std::string(layout) == "group") return false;
    fail(ErrorKind::Usage, "AOF_COVERAGE_LAYOUT=", layout, ": expected item or group");
  }
  return device.type == "cpu";
}

// The work-group layout on a CPU device is a test of its logic, not a way to run it: PoCL
// 3.1 (LLVM 15) miscompiles its barrier regions when optimising (writes to local memory lost
// when one function is inlined into two barrier regions; reduced to a 30-line kernel, see
// docs/BENCHMARKS.md), so there it is built without optimisation.
std::string buildOptions(const DeviceDescription& device, const OpenClRuntime& runtime) {
  std::string options = kBuildOptions;
  if (runtime.pointPerWorkItem) {
    // The coverage filter's vector width: the device's native float width (AVX-512 16,
    // AVX2 and narrower 8); AOF_FILTER_LANES=8|16 overrides it (the tests run both).
    unsigned lanes = runtime.device.getInfo<CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT>() >= 16 ? 16 : 8;
    if (const char* forced = std::getenv("AOF_FILTER_LANES"); forced && *forced) {
      if (std::string(forced) != "8" && std::string(forced) != "16")
        fail(ErrorKind::Usage, "AOF_FILTER_LANES=", forced, ": expected 8 or 16");
      lanes = std::string(forced) == "8" ? 8 : 16;
    }
    options += " -DAOF_POINT_PER_WORK_ITEM -DAOF_FILTER_LANES=" + std::to_string(lanes);
  }
  else if (device.type == "cpu") options += " -cl-opt-disable";
  if (runtime.coverageStatistics) options += " -DAOF_COVERAGE_STATS";
  return options;
}

// The built program's binary, kept by the project (PITFALLS.md: PoCL's own cache still
// preprocesses the source on every build, ~30-40 ms a process): keyed by the source, the
// options and the device and driver, checksummed, written atomically. AOF_KERNEL_CACHE_DIR
// names the folder (default: the field cache's folder, kernels/), `off` disables it.
std::string kernelCacheFile(const cl::Device& device, const std::string& source, const std::string& options) {
  std::string directory;
  if (const char* dir = std::getenv("AOF_KERNEL_CACHE_DIR"); dir && *dir) {
    if (std::string(dir) == "off") return "";
    directory = dir;
  } else {
    directory = defaultCacheDirectory() + "/kernels";
  }
  XXH3_state_t* state = XXH3_createState();
  XXH3_128bits_reset(state);
  const std::string identity = cl::Platform(device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_VERSION>() + "\n" +
                               device.getInfo<CL_DEVICE_NAME>() + "\n" + device.getInfo<CL_DEVICE_VERSION>() + "\n" +
                               device.getInfo<CL_DRIVER_VERSION>() + "\n" + options + "\n";
  XXH3_128bits_update(state, identity.data(), identity.size());
  XXH3_128bits_update(state, source.data(), source.size());
  const XXH128_hash_t hash = XXH3_128bits_digest(state);
  XXH3_freeState(state);
  char name[40];
  std::snprintf(name, sizeof name, "%016llx%016llx", static_cast<unsigned long long>(hash.high64),
                static_cast<unsigned long long>(hash.low64));
  return directory + "/" + name + ".clbin";
}

constexpr char kBinaryMagic[8] = {'A', 'O', 'F', 'C', 'L', 'B', 'I', 'N'};

// The binary in `file` when it is whole (magic, size, checksum); empty otherwise.
std::vector<unsigned char> readKernelBinary(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof kBinaryMagic + 16 || std::memcmp(bytes.data(), kBinaryMagic, sizeof kBinaryMagic) != 0)
    return {};
  std::uint64_t size = 0, checksum = 0;
  std::memcpy(&size, bytes.data() + 8, 8);
  if (size != bytes.size() - 24) return {};
  std::memcpy(&checksum, bytes.data() + bytes.size() - 8, 8);
  if (XXH3_64bits(bytes.data() + 16, size) != checksum) return {};
  return std::vector<unsigned char>(bytes.begin() + 16, bytes.end() - 8);
}

void writeKernelBinary(const std::string& file, const std::vector<unsigned char>& binary) {
  std::error_code error;
  std::filesystem::create_directories(std::filesystem::path(file).parent_path(), error);
  std::string bytes(kBinaryMagic, sizeof kBinaryMagic);
  const std::uint64_t size = binary.size(), checksum = XXH3_64bits(binary.data(), binary.size());
  bytes.append(reinterpret_cast<const char*>(&size), 8);
  bytes.append(reinterpret_cast<const char*>(binary.data()), binary.size());
  bytes.append(reinterpret_cast<const char*>(&checksum), 8);
  try {
    writeFileAtomically(file, bytes);
  } catch (const Error& e) {
    logWarning(std::string("kernel cache not written: ") + e.what());  // a cache: the bake goes on
  }
}

// The program from the project's binary cache, or built from source (and then cached).
cl::Program buildProgram(OpenClRuntime& runtime, const std::string& source, const std::string& options) {
  runtime.programOrigin = "source";
  const std::string file = kernelCacheFile(runtime.device, source, options);
  if (!file.empty()) {
    const std::vector<unsigned char> binary = readKernelBinary(file);
    if (!binary.empty()) {
      try {
        cl::Program program(runtime.context, {runtime.device}, cl::Program::Binaries{binary});
        program.build({runtime.device}, options.c_str());
        runtime.programOrigin = "binary cache";
        return program;
      } catch (const cl::Error&) {
        // a binary this driver no longer takes: built again from source below
      }
    }
  }
  cl::Program program(runtime.context, source);
  try {
    program.build({runtime.device}, options.c_str());
  } catch (const cl::Error& error) {
    const std::string log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(runtime.device);
    std::istringstream lines(log);
    std::string first, line;
    while (std::getline(lines, line))
      if (line.find("error") != std::string::npos) {
        first = line;
        break;
      }
    if (!log.empty()) logWarning("kernel build log for " + runtime.deviceName + ":\n" + log);
    fail(ErrorKind::Device, runtime.deviceName, ": kernel build failed: ", openClErrorName(error.err()),
         first.empty() ? "" : ": ", first);
  }
  if (!file.empty()) {
    const auto binaries = program.getInfo<CL_PROGRAM_BINARIES>();
    if (binaries.size() == 1 && !binaries[0].empty()) writeKernelBinary(file, binaries[0]);
  }
  return program;
}

void checkLayouts(OpenClRuntime& runtime) {
  constexpr int kStructs = 8;
  cl::Buffer sizes(runtime.context, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * kStructs);
  cl::Kernel probe(runtime.program, "aofLayoutProbe");
  probe.setArg(0, sizes);
  runtime.queue.enqueueNDRangeKernel(probe, cl::NullRange, cl::NDRange(1), cl::NullRange);
  cl_uint device[kStructs];
  runtime.queue.enqueueReadBuffer(sizes, CL_TRUE, 0, sizeof device, device);
  const cl_uint host[kStructs] = {sizeof(AofRowPrefix), sizeof(AofSamplePoint), sizeof(AofCoverage),
                                  sizeof(AofFitTask),   sizeof(AofTexelFit),    sizeof(AofCluster),
                                  sizeof(AofLevel),     sizeof(AofSelfCell)};
  for (int i = 0; i < kStructs; ++i)
    if (device[i] != host[i])
      fail(ErrorKind::Device, runtime.deviceName, ": struct layout ", i, " is ", device[i], " bytes on the device but ",
           host[i], " on the host");
}

}  // namespace

const char* openClBuildOptions() { return kBuildOptions; }

std::string openClDeviceClass(const std::string& spec) {
  const DeviceDescription d = findDevice(spec).description;
  return d.platform + ": " + d.name + " (" + d.version + ")" + (pointPerWorkItem(d) ? "" : " [work-group layout]");
}

const char* openClErrorName(int code) {
  switch (code) {
#define AOF_CL_ERROR(name) \
  case name:               \
    return #name;
    AOF_CL_ERROR(CL_DEVICE_NOT_FOUND)
    AOF_CL_ERROR(CL_DEVICE_NOT_AVAILABLE)
    AOF_CL_ERROR(CL_COMPILER_NOT_AVAILABLE) AOF_CL_ERROR(CL_MEM_OBJECT_ALLOCATION_FAILURE)
        AOF_CL_ERROR(CL_OUT_OF_RESOURCES) AOF_CL_ERROR(CL_OUT_OF_HOST_MEMORY) AOF_CL_ERROR(CL_BUILD_PROGRAM_FAILURE)
            AOF_CL_ERROR(CL_INVALID_VALUE) AOF_CL_ERROR(CL_INVALID_DEVICE) AOF_CL_ERROR(CL_INVALID_CONTEXT)
                AOF_CL_ERROR(CL_INVALID_COMMAND_QUEUE) AOF_CL_ERROR(CL_INVALID_MEM_OBJECT)
                    AOF_CL_ERROR(CL_INVALID_BUILD_OPTIONS) AOF_CL_ERROR(CL_INVALID_PROGRAM)
                        AOF_CL_ERROR(CL_INVALID_PROGRAM_EXECUTABLE) AOF_CL_ERROR(CL_INVALID_KERNEL_NAME)
                            AOF_CL_ERROR(CL_INVALID_KERNEL) AOF_CL_ERROR(CL_INVALID_ARG_INDEX)
                                AOF_CL_ERROR(CL_INVALID_ARG_VALUE) AOF_CL_ERROR(CL_INVALID_ARG_SIZE)
                                    AOF_CL_ERROR(CL_INVALID_KERNEL_ARGS) AOF_CL_ERROR(CL_INVALID_WORK_DIMENSION)
                                        AOF_CL_ERROR(CL_INVALID_WORK_GROUP_SIZE) AOF_CL_ERROR(CL_INVALID_WORK_ITEM_SIZE)
                                            AOF_CL_ERROR(CL_INVALID_GLOBAL_OFFSET) AOF_CL_ERROR(CL_INVALID_BUFFER_SIZE)
                                                AOF_CL_ERROR(CL_INVALID_GLOBAL_WORK_SIZE)
                                                    AOF_CL_ERROR(CL_INVALID_OPERATION) AOF_CL_ERROR(CL_INVALID_PLATFORM)
                                                        AOF_CL_ERROR(CL_MAP_FAILURE)
                                                            AOF_CL_ERROR(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
#undef AOF_CL_ERROR
                                                                default : return "unknown OpenCL error";
  }
}

void rethrowOpenCl(const cl::Error& error, const std::string& deviceName) {
  fail(ErrorKind::Device, deviceName, ": ", error.what(), " failed: ", openClErrorName(error.err()), " (", error.err(),
       ")");
}

std::vector<DeviceDescription> listOpenClDevices() {
  std::vector<DeviceDescription> result;
  for (const auto& d : allDevices()) result.push_back(d.description);
  return result;
}

DeviceDescription selectOpenClDevice(const std::string& spec) { return findDevice(spec).description; }

OpenClRuntime& openClRuntime(const std::string& spec) {
  const auto start = std::chrono::steady_clock::now();
  static std::mutex mutex;
  static std::map<cl_device_id, std::unique_ptr<OpenClRuntime>> runtimes;
  const FoundDevice found = findDevice(spec);
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = runtimes[found.device()];
  if (slot) return *slot;
  auto runtime = std::make_unique<OpenClRuntime>();
  runtime->device = found.device;
  runtime->deviceName = found.description.platform + ": " + found.description.name;
  runtime->pointPerWorkItem = pointPerWorkItem(found.description);
  if (const char* statistics = std::getenv("AOF_COVERAGE_STATS"); statistics && std::string(statistics) == "1")
    runtime->coverageStatistics = true;
  try {
    runtime->context = cl::Context(runtime->device);
    runtime->queue = cl::CommandQueue(runtime->context, runtime->device);
    std::string source(detail::kKernelSource);
    // AOF_FAULT_INJECT_KERNEL_ERROR=1: the tests' way to reach the build-failure path.
    if (const char* inject = std::getenv("AOF_FAULT_INJECT_KERNEL_ERROR"); inject && std::string(inject) == "1")
      source += "\n#error injected kernel build failure\n";
    runtime->program = buildProgram(*runtime, source, buildOptions(found.description, *runtime));
    checkLayouts(*runtime);
  } catch (const cl::Error& error) {
    rethrowOpenCl(error, runtime->deviceName);
  }
  runtime->setupSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  slot = std::move(runtime);
  return *slot;
}

}  // namespace aof
