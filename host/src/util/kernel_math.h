// The kernels' shared math (kernels/aof_math.h) on the host, once per precision:
// aof::mathf matches the device (float) and the GLSL runtime; aof::mathd is the
// double-precision reference path.
#pragma once

#include <cmath>

#include "aof_types.h"

namespace aof {

// The OpenCL C built-ins aof_math.h calls, as their <cmath> overloads.
namespace kernel_builtins {
using std::acos;
using std::atan2;
using std::fabs;
using std::floor;
using std::frexp;
using std::ldexp;
using std::pow;
using std::rint;
using std::sqrt;
}  // namespace kernel_builtins

namespace mathf {
using namespace kernel_builtins;
typedef float aof_real;
#define AOF_FN inline
#define AOF_GLOBAL
#define AOF_R(x) (static_cast<aof_real>(x))
#include "aof_math.h"
}  // namespace mathf

namespace mathd {
using namespace kernel_builtins;
typedef double aof_real;
#include "aof_math.h"
}  // namespace mathd

#undef AOF_FN
#undef AOF_GLOBAL
#undef AOF_R

static_assert(sizeof(AofCluster) == 64, "AofCluster layout");
static_assert(sizeof(AofLevel) == 16, "AofLevel layout");
static_assert(sizeof(AofRowPrefix) == 16, "AofRowPrefix layout");
static_assert(sizeof(AofSamplePoint) == 16, "AofSamplePoint layout");
static_assert(sizeof(AofCoverage) == 16, "AofCoverage layout");
static_assert(sizeof(AofFitTask) == 20, "AofFitTask layout");
static_assert(sizeof(AofTexelFit) == 64, "AofTexelFit layout");

}  // namespace aof
