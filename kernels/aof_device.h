/* Device-side prelude: binds aof_math.h to float in OpenCL C. */
#ifndef AOF_DEVICE_H
#define AOF_DEVICE_H
#include "aof_types.h"
typedef float aof_real;
#define AOF_FN static inline
#define AOF_GLOBAL __global
#define AOF_R(x) ((float)(x))
#include "aof_math.h"
#endif
