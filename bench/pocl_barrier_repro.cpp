// Why the coverage kernel's work-group layout is built without optimisation on CPU devices
// (host/src/bake/opencl/opencl_device.cpp): a 30-line kernel that PoCL 3.1 (LLVM 15, Debian 12) runs
// wrongly when it optimises. Lane 0 sets 4 bits of a local word through a helper with an
// integer min/max and a branch, reads the word back, the lanes meet at a barrier, lane 0
// sets 2 more bits through the same helper; the word must end with 6 bits set and the first
// read must see 4. Built optimised, PoCL's work-group function loses every write (0 and 0);
// with -cl-opt-disable it gives 6 and 4. Prints both on the default OpenCL device.
//   build/bench/pocl_barrier_repro
#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <cstdio>

namespace {

const char* const kSource = R"(
static void setSpan(__local uint* mask, int i0, int i1) {
  int first = max(i0, i0 - 1), last = min(i1, i1 + 1);
  if (first <= last) {
    int w = first >> 5;
    atomic_or(mask + w, (0xffffffffu >> (uint)(31 - (min(last, 32 * w + 31) - 32 * w))) &
                            (0xffffffffu << (uint)(max(first, 32 * w) - 32 * w)));
  }
}
__kernel __attribute__((reqd_work_group_size(64, 1, 1))) void repro(__global uint* out) {
  __local uint mask[8];
  uint lane = get_local_id(0);
  uint firstRead = 0;
  if (lane < 8) mask[lane] = 0;
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lane == 0) { setSpan(mask, 0, 3); firstRead = popcount(mask[0]); }
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lane == 0) setSpan(mask, 4, 5);
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lane == 0) { out[0] = popcount(mask[0]); out[1] = firstRead; }
}
)";

}  // namespace

int main() {
  try {
    const cl::Device device = cl::Device::getDefault();
    const cl::Context context(device);
    cl::CommandQueue queue(context, device);
    std::printf("device: %s (%s)\n", device.getInfo<CL_DEVICE_NAME>().c_str(),
                device.getInfo<CL_DRIVER_VERSION>().c_str());
    for (const char* options : {"-cl-std=CL1.2", "-cl-std=CL1.2 -cl-opt-disable"}) {
      cl::Program program(context, kSource);
      program.build({device}, options);
      cl::Kernel kernel(program, "repro");
      cl::Buffer out(context, CL_MEM_WRITE_ONLY, 2 * sizeof(cl_uint));
      kernel.setArg(0, out);
      queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(64), cl::NDRange(64));
      cl_uint result[2] = {0, 0};
      queue.enqueueReadBuffer(out, CL_TRUE, 0, sizeof result, result);
      std::printf("%-32s bits set %u (expected 6), first read %u (expected 4): %s\n", options, result[0], result[1],
                  result[0] == 6 && result[1] == 4 ? "right" : "WRONG");
    }
  } catch (const cl::Error& error) {
    std::fprintf(stderr, "pocl_barrier_repro: %s failed (%d)\n", error.what(), error.err());
    return 1;
  }
  return 0;
}
