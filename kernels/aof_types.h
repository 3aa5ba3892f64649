/* Struct layouts and limits shared by the OpenCL kernels and the C++ host.
 * Compiles as OpenCL C 1.2 and as C++17. Scalar fields only: a float3 is 16 bytes on the
 * device and 12 on the host. The host checks every size with static_assert and against the
 * device with the aofLayoutProbe kernel. */
#ifndef AOF_TYPES_H
#define AOF_TYPES_H

#ifdef __OPENCL_C_VERSION__
typedef uint aof_u32;
#else
#include <cstdint>
typedef std::uint32_t aof_u32;
#endif

/* Largest depth-cube face the coverage kernel supports; fixes its private bit mask size so
 * that one program (one option string) serves every resolution. */
#define AOF_MAX_COVERAGE_FACE 64
/* The coverage mask stores each texel row of a face in whole 32-bit words (one word per row
 * up to 32 texels), so that a row's covered span is set, and reduced, with word operations. */
#define AOF_COVERAGE_WORDS_PER_ROW(face) (((face) + 31u) / 32u)
#define AOF_COVERAGE_WORDS(face) (6u * (face) * AOF_COVERAGE_WORDS_PER_ROW(face))
#define AOF_MAX_COVERAGE_WORDS AOF_COVERAGE_WORDS(AOF_MAX_COVERAGE_FACE)

/* The local size every kernel is enqueued with (global sizes are padded to it): one work-group
 * function per kernel on PoCL. */
#define AOF_LOCAL_SIZE 64

/* Prefix sums along one depth-cube texel row: entry i of a row holds, over the row's first i
 * texels, the exact solid angle and the integral of w dw. A covered span [i0, i1] of the row
 * contributes entry (i1 + 1) minus entry i0. */
typedef struct {
  float Omega, upsilonX, upsilonY, upsilonZ;
} AofRowPrefix;

/* The occluder as the coverage kernel reads it: clusters (meshoptimizer meshlets) of at most
 * AOF_CLUSTER_MAX_TRIANGLES triangles, each with a bounding box, a bounding sphere and a
 * normal cone. A cluster's triangles are corner soups in blocks of AOF_SOUP_BLOCK
 * (kernels/coverage.cl), padded to whole blocks, from float index soupOffset on. */
#define AOF_CLUSTER_MAX_VERTICES 64
/* Clusters in a group (occluder_clusters.h): the kernel tests a group's bounds first where it
 * walks many clusters in their order. */
#define AOF_CLUSTER_GROUP 16
#define AOF_CLUSTER_MAX_TRIANGLES 64 /* at most AOF_LOCAL_SIZE: a lane per triangle on GPUs */
#define AOF_SOUP_BLOCK 16

typedef struct {
  float lowX, lowY, lowZ, highX, highY, highZ; /* the vertices' bounding box */
  float centreX, centreY, centreZ, radius; /* contains the cluster's vertices as rounded */
  /* Every triangle's unit normal (b - a) x (c - a) lies within asin(sinSpread) of the axis;
   * sinSpread >= 1: no such cone (normals spread over a hemisphere or more). */
  float axisX, axisY, axisZ, sinSpread;
  aof_u32 soupOffset, triangleCount;
} AofCluster;

/* One level of detail of the occluder: a range of clusters, and whether that level is a
 * closed oriented surface (one facing covers all from outside the hull). */
typedef struct {
  aof_u32 clusterBegin, clusterCount, closedSurface, unused;
} AofLevel;

/* The counters of a coverage statistics build (AOF_COVERAGE_STATS), per level of detail. */
#define AOF_STAT_POINTS 0
#define AOF_STAT_CLUSTERS 1         /* clusters tested */
#define AOF_STAT_CLUSTERS_KEPT 2    /* ... and not skipped */
#define AOF_STAT_TRIANGLES 3        /* triangles of the kept clusters, filtered */
#define AOF_STAT_SPANNING 4         /* candidates spanning faces */
#define AOF_STAT_COVERED 5          /* one-face candidates whose box was covered already */
#define AOF_STAT_RASTERISED 6       /* one-face candidates rasterised */
#define AOF_STAT_ROWS 7             /* ... their box rows */
#define AOF_STAT_LOW_BLOCKS 8       /* blocks of 16 with boxes of one or two rows to test */
#define AOF_STAT_LOW_RASTERISED 9   /* such boxes rasterised sixteen at a time */
#define AOF_STAT_BLOCKS 10          /* blocks of 16 (8) triangles of the kept clusters */
#define AOF_STAT_BLOCKS_AWAY 11     /* ... dropped whole: every triangle faces away */
#define AOF_STAT_COUNT 12
#define AOF_STAT_LEVELS 16

/* A sample point in the field frame (bounding radii, relative to the centre o). */
typedef struct {
  float x, y, z, r;
} AofSamplePoint;

/* Self-occlusion's shared far field (host/src/bake/self_occlusion.cpp): shading vertices near
 * each other with similar normals form a cell. The clusters wholly beyond nearRadius of the
 * cell's centre are rendered once, from the centre, into a coverage mask that each vertex of
 * the cell starts from; each vertex renders the clusters reaching within nearRadius itself.
 * Every vertex of the cell lies within reach of the centre (the far clusters' parallax is at
 * most reach / nearRadius) and has |n - n_cell| <= spread, n_cell the members' mean normal,
 * which the far pass reads as its point's hemisphere normal. */
typedef struct {
  float centreX, centreY, centreZ, nearRadius;
  float spread, reach, unused0, unused1;
} AofSelfCell;

/* The coverage kernel's passes (its argument farPass). */
#define AOF_PASS_WHOLE 0u /* every cluster, at each point */
#define AOF_PASS_NEAR 1u  /* a vertex of a cell: its near clusters, from the cell's far mask on */
#define AOF_PASS_FAR 2u   /* a cell, at its centre: its far clusters, into the cell's far mask */
#define AOF_NO_CELL 0xffffffffu /* AOF_PASS_NEAR: a point in no cell, which renders every cluster */

/* Omega and the unnormalised integral of V(x, w) w dw at one sample point. */
typedef struct {
  float Omega, upsilonX, upsilonY, upsilonZ;
} AofCoverage;

/* A fine texel contributing to a stored texel's fit, with its low-pass filter weight. */
typedef struct {
  aof_u32 fineTexel; /* index into the batch's fine texels */
  float weight;
} AofNeighbour;

/* What the fit of one stored texel needs besides the samples. */
typedef struct {
  aof_u32 neighbourBegin, neighbourEnd;
  float rMin, rMax; /* radial range the model must be valid on */
  float r0;         /* the stored texel's hull distance (aofCentreDrift) */
} AofFitTask;

/* The fitted radial model of one stored texel, plus fit diagnostics. */
typedef struct {
  float a, b, c, C0x, C0y, C0z, C1x, C1y, C1z, d, e, C2x, C2y, C2z;
  float omegaRms;   /* weighted RMS of Omega residuals */
  aof_u32 flags;    /* AOF_FIT_* bits */
} AofTexelFit;

#define AOF_FIT_EMPTY 1u          /* no sample saw the occluder */
#define AOF_FIT_OMEGA_FALLBACK 2u /* no valid quadratic start: a constant model was the start */
#define AOF_FIT_DIRECTION_CLAMPED 4u /* C0 or C1 left its allowed ball and was projected back */

#endif
