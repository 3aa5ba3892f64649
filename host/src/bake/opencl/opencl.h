// Internal: the OpenCL C++ headers with the project's fixed configuration (PITFALLS.md).
#pragma once

// Target 1.2, everything the kernels need: Debian 12's headers with target 300 and minimum
// 120 call detail::getContextPlatformVersion, which they only define for minimum < 120.
#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <string>

namespace aof {

struct OpenClRuntime {
  cl::Device device;
  cl::Context context;
  cl::CommandQueue queue;
  cl::Program program;
  std::string deviceName;
  // The coverage kernel's work layout (kernels/coverage.cl): one work-item per sample point
  // (CPUs) or one work-group per sample point (GPUs and accelerators).
  bool pointPerWorkItem = false;
  // A profiling build (AOF_COVERAGE_STATS=1): the coverage kernel counts what it did.
  bool coverageStatistics = false;
  // Finding the device, the context and the program: seconds, and where the program came
  // from ("binary cache", or "source": PoCL may still have found it in its own cache).
  double setupSeconds = 0.0;
  std::string programOrigin;
};

// Finds the device by spec and returns its runtime, building the program on first use.
OpenClRuntime& openClRuntime(const std::string& spec);

// Rethrows a cl::Error as aof::Error (Device) with the call, error name and device.
[[noreturn]] void rethrowOpenCl(const cl::Error& error, const std::string& deviceName);

}  // namespace aof
