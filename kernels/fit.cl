/* Per-texel fit of the radial model (METHOD.md, Precomputation steps 4 and 5); the math is
 * aofFitTexel in aof_math.h, shared with the double-precision reference path. */
#include "aof_device.h"

__kernel void aofFitTexels(__global const AofFitTask* tasks, uint taskCount,
                           __global const uint* fineIndex, __global const float* fineWeight,
                           uint radialCount, __global const AofSamplePoint* points,
                           __global const AofCoverage* coverage, __global AofTexelFit* fits,
                           uint extendedModel) {
  uint id = (uint)get_global_id(0);
  if (id >= taskCount) return;
  AofFitTask task = tasks[id];
  float model[14];
  float omegaRms;
  uint flags = aofFitTexel(task.rMin, task.rMax, task.r0, (int)extendedModel, model, &omegaRms,
                           fineIndex + task.neighbourBegin, fineWeight + task.neighbourBegin,
                           task.neighbourEnd - task.neighbourBegin, radialCount,
                           (__global const float*)points, (__global const float*)coverage);
  AofTexelFit fit;
  fit.a = model[0];
  fit.b = model[1];
  fit.c = model[2];
  fit.C0x = model[3];
  fit.C0y = model[4];
  fit.C0z = model[5];
  fit.C1x = model[6];
  fit.C1y = model[7];
  fit.C1z = model[8];
  fit.d = model[9];
  fit.e = model[10];
  fit.C2x = model[11];
  fit.C2y = model[12];
  fit.C2z = model[13];
  fit.omegaRms = omegaRms;
  fit.flags = flags;
  fits[id] = fit;
}

/* Writes sizeof() of every shared struct, so the host can check its layouts match. */
__kernel void aofLayoutProbe(__global uint* sizes) {
  if (get_global_id(0) != 0) return;
  sizes[0] = (uint)sizeof(AofRowPrefix);
  sizes[1] = (uint)sizeof(AofSamplePoint);
  sizes[2] = (uint)sizeof(AofCoverage);
  sizes[3] = (uint)sizeof(AofFitTask);
  sizes[4] = (uint)sizeof(AofTexelFit);
  sizes[5] = (uint)sizeof(AofCluster);
  sizes[6] = (uint)sizeof(AofLevel);
  sizes[7] = (uint)sizeof(AofSelfCell);
}
