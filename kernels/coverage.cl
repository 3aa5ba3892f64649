/* Depth-cube rendering and reduction (METHOD.md, Precomputation step 3).
 *
 * At each sample point p every triangle of the occluder is rasterised into a small cube map
 * around p: a texel is covered when the ray through its centre hits a triangle. Visibility is
 * binary, so the cube keeps coverage bits only (no depth), one bit per texel, rows of a face
 * in whole 32-bit words; the covered texels are then reduced to Omega and the solid-angle
 * weighted sum of their directions.
 *
 * The rasteriser is built for throughput (issue 12):
 *  - Edge functions need no projection and no clipping. With a, b, c the corners relative to
 *    p, the ray along d hits the triangle exactly when d lies in the cone they span:
 *    s (a x b).d >= 0, s (b x c).d >= 0, s (c x a).d >= 0 with s = sign det(a, b, c). On a
 *    cube face d = e_m + u e_u + v e_v, so each edge function is linear in the face's texel
 *    coordinates, with coefficients that are signed components of the edge's normal.
 *  - Each texel row of a face is covered in one span, bounded by each edge's crossing of the
 *    row, and set with two word operations (Masked Occlusion Culling's per-scanline masks,
 *    Hasselgren et al. 2016, exact where a look-up table of quantised edges would round).
 *  - Shared edges are watertight: without contraction to fma, b x a is bitwise -(a x b) and
 *    every later step is symmetric under negation, so a texel centre on an edge shared by two
 *    triangles is covered by at least one of them.
 *  - Triangles come in clusters (meshoptimizer meshlets of at most 64 vertices and 64
 *    triangles). A cluster is skipped when its bounding sphere's projection holds no texel
 *    centre, or only texel centres already covered (coverage saturates: Masked Occlusion
 *    Culling's early out), or, for a closed oriented occluder seen from outside its hull,
 *    when its normal cone shows every triangle faces away. Vertices are projected once per
 *    cluster and point, not once per triangle corner.
 *  - A triangle whose corners project onto one face is bounded by their texel box; a box
 *    holding no texel centre, or only covered ones, costs a few comparisons. Triangles
 *    spanning faces are bounded per face by their corners in front of the face plane and the
 *    directions in which edges leave through it.
 *
 * Two work layouts, one source, chosen per device at build time:
 *  - AOF_POINT_PER_WORK_ITEM (CPUs): one work-item per sample point, the cube's bits in
 *    private memory, no barriers and no atomics;
 *  - otherwise (GPUs): one work-group per sample point, AOF_LOCAL_SIZE lanes share the
 *    cube's bits in local memory; lane k projects cluster vertex k and rasterises cluster
 *    triangle k (clusters have at most AOF_LOCAL_SIZE of each), and the lanes reduce the
 *    bits together. */
#include "aof_device.h"

/* Watertightness needs b x a == -(a x b) bit for bit: no implicit a * b + c contraction. */
#pragma OPENCL FP_CONTRACT OFF

/* A texel box this far outside the exact projected box is still tested: the corners'
 * projection rounds; the edge functions then decide. In texels. */
#define AOF_BOX_SLACK 1.0e-3f

/* The three components of (x, y, z) along a face's e_u, e_v and major axis e_m
 * (aofFaceDirection: d = e_m + u e_u + v e_v). */
static inline void aofFaceComponents(uint face, float x, float y, float z, float* cu, float* cv,
                                     float* cm) {
  switch (face) {
    case 0u: *cu = -z; *cv = -y; *cm = x; break;
    case 1u: *cu = z; *cv = -y; *cm = -x; break;
    case 2u: *cu = x; *cv = z; *cm = y; break;
    case 3u: *cu = x; *cv = -z; *cm = -y; break;
    case 4u: *cu = x; *cv = -y; *cm = z; break;
    default: *cu = -x; *cv = -y; *cm = -z; break;
  }
}

/* Texel coordinate (texel i's centre at i) of face coordinate u in [-1, 1]. */
static inline float aofTexelCoord(float u, float halfSize) { return (u + 1.0f) * halfSize - 0.5f; }

/* A triangle's edge functions on one face, in texel coordinates: E_k(i, j) = A_k i + B_k j +
 * C_k >= 0 for the texel centres the triangle covers. */
typedef struct {
  float A[3], B[3], C[3];
} AofEdges;

/* n: the three edge normals s (a x b), s (b x c), s (c x a), 3 floats each. */
static inline void aofEdgesOnFace(const float* n, uint face, uint size, AofEdges* edges) {
  float halfSize = 0.5f * (float)size, halfSizeLess = 0.5f * (float)(size - 1u);
  for (int k = 0; k < 3; ++k) {
    float nu, nv, nm;
    aofFaceComponents(face, n[3 * k], n[3 * k + 1], n[3 * k + 2], &nu, &nv, &nm);
    /* E = n.(e_m + u e_u + v e_v) with u = (2 i + 1) / size - 1, times size / 2 */
    edges->A[k] = nu;
    edges->B[k] = nv;
    edges->C[k] = halfSize * nm - halfSizeLess * (nu + nv);
  }
}

/* Bits [from, to] of a 32-bit word, 0 <= from <= to <= 31. */
static inline uint aofBitRange(int from, int to) {
  return (0xffffffffu >> (uint)(31 - to)) & (0xffffffffu << (uint)from);
}

#ifdef AOF_POINT_PER_WORK_ITEM
#define AOF_MASK_SPACE
#define AOF_MASK_OR(word, bits) (*(word) |= (bits))
#else
#define AOF_MASK_SPACE __local
#define AOF_MASK_OR(word, bits) atomic_or((word), (bits))
#endif

/* True when every texel centre of row `row` (a face row's words) in [i0, i1] is covered. */
static inline bool aofSpanCovered(AOF_MASK_SPACE const uint* row, int i0, int i1) {
  for (int w = i0 >> 5; w <= (i1 >> 5); ++w) {
    uint bits = aofBitRange(max(i0, 32 * w) - 32 * w, min(i1, 32 * w + 31) - 32 * w);
    if ((row[w] & bits) != bits) return false;
  }
  return true;
}

static inline bool aofBoxCovered(AOF_MASK_SPACE const uint* mask, uint face, int i0, int i1,
                                 int j0, int j1, uint size) {
  uint wordsPerRow = AOF_COVERAGE_WORDS_PER_ROW(size);
  for (int j = j0; j <= j1; ++j)
    if (!aofSpanCovered(mask + (face * size + (uint)j) * wordsPerRow, i0, i1)) return false;
  return true;
}

/* Covers, row by row, the texel centres of box [i0, i1] x [j0, j1] of `face` where all three
 * edge functions are >= 0. Each edge bounds the row's span on one side: A > 0 from its
 * crossing t = -(B j + C) / A onwards, A < 0 up to it, A = 0 all or nothing. */
static void aofRasteriseBox(AOF_MASK_SPACE uint* mask, uint face, const AofEdges* edges, int i0,
                            int i1, int j0, int j1, uint size) {
  uint wordsPerRow = AOF_COVERAGE_WORDS_PER_ROW(size);
  float low = (float)i0 - 1.0f, high = (float)i1 + 1.0f;
  for (int j = j0; j <= j1; ++j) {
    float from = low, to = high;
    for (int k = 0; k < 3; ++k) {
      float rowValue = edges->B[k] * (float)j + edges->C[k];
      float A = edges->A[k];
      if (A == 0.0f) {
        if (rowValue < 0.0f) to = low; /* empty */
      } else {
        /* -(rowValue / A) is the same float for an edge and its negation */
        float t = -(rowValue / A);
        if (A > 0.0f) from = fmax(from, t);
        else to = fmin(to, t);
      }
    }
    int first = max(i0, (int)ceil(fmin(from, high)));
    int last = min(i1, (int)floor(fmax(to, low)));
    if (first > last) continue;
    AOF_MASK_SPACE uint* row = mask + (face * size + (uint)j) * wordsPerRow;
    for (int w = first >> 5; w <= (last >> 5); ++w)
      AOF_MASK_OR(row + w, aofBitRange(max(first, 32 * w) - 32 * w, min(last, 32 * w + 31) - 32 * w));
  }
}

/* Clamps a texel box to the face and says whether it is empty. */
static inline bool aofClampBox(float xMin, float xMax, float yMin, float yMax, uint size,
                               int* i0, int* i1, int* j0, int* j1) {
  float limit = (float)size;
  *i0 = (int)ceil(fmax(xMin - AOF_BOX_SLACK, -1.0f));
  *i1 = (int)floor(fmin(xMax + AOF_BOX_SLACK, limit));
  *j0 = (int)ceil(fmax(yMin - AOF_BOX_SLACK, -1.0f));
  *j1 = (int)floor(fmin(yMax + AOF_BOX_SLACK, limit));
  *i0 = max(*i0, 0);
  *j0 = max(*j0, 0);
  *i1 = min(*i1, (int)size - 1);
  *j1 = min(*j1, (int)size - 1);
  return *i0 > *i1 || *j0 > *j1;
}

/* The projected vertices of one cluster at one sample point: position relative to p, the face
 * its direction falls on and its texel coordinates there. */
typedef struct {
  float x, y, z, texelX, texelY;
  uint face;
} AofProjected;

static inline AofProjected aofProjectVertex(__global const AofClusterVertex* vertex, float px,
                                            float py, float pz, float halfSize) {
  AofProjected out;
  out.x = vertex->x - px;
  out.y = vertex->y - py;
  out.z = vertex->z - pz;
  float u, v;
  aofFaceCoords(out.x, out.y, out.z, &out.face, &u, &v);
  out.texelX = aofTexelCoord(u, halfSize);
  out.texelY = aofTexelCoord(v, halfSize);
  return out;
}

/* Rasterises triangle (a, b, c) (projected vertices of the current cluster). keepFacing < 0
 * keeps only triangles with det(a, b, c) < 0 (a closed oriented occluder seen from outside its
 * hull: one facing covers all), 0 keeps both. */
static void aofRasteriseTriangle(AOF_MASK_SPACE uint* mask, const AofProjected* a,
                                 const AofProjected* b, const AofProjected* c, int keepFacing,
                                 uint size) {
  int i0, i1, j0, j1;
  bool oneFace = a->face == b->face && a->face == c->face;
  if (oneFace) {
    /* Cheap tests first: the facing from the projected corners (on every face det < 0 is a
     * counter-clockwise projection in texel coordinates), the box, the saturated box. */
    if (keepFacing < 0) {
      float orientation = (b->texelX - a->texelX) * (c->texelY - a->texelY) -
                          (b->texelY - a->texelY) * (c->texelX - a->texelX);
      if (!(orientation > 0.0f)) return;
    }
    if (aofClampBox(fmin(a->texelX, fmin(b->texelX, c->texelX)), fmax(a->texelX, fmax(b->texelX, c->texelX)),
                    fmin(a->texelY, fmin(b->texelY, c->texelY)), fmax(a->texelY, fmax(b->texelY, c->texelY)),
                    size, &i0, &i1, &j0, &j1))
      return;
    if (aofBoxCovered(mask, a->face, i0, i1, j0, j1, size)) return;
  }
  /* The edge normals and the orientation s = sign det(a, b, c). */
  float n[9];
  n[0] = a->y * b->z - a->z * b->y;
  n[1] = a->z * b->x - a->x * b->z;
  n[2] = a->x * b->y - a->y * b->x;
  n[3] = b->y * c->z - b->z * c->y;
  n[4] = b->z * c->x - b->x * c->z;
  n[5] = b->x * c->y - b->y * c->x;
  n[6] = c->y * a->z - c->z * a->y;
  n[7] = c->z * a->x - c->x * a->z;
  n[8] = c->x * a->y - c->y * a->x;
  float det = a->x * n[3] + a->y * n[4] + a->z * n[5];
  if (det == 0.0f || (keepFacing < 0 && det > 0.0f)) return; /* edge-on, or culled */
  if (det < 0.0f)
    for (int k = 0; k < 9; ++k) n[k] = -n[k];
  AofEdges edges;
  if (oneFace) {
    aofEdgesOnFace(n, a->face, size, &edges);
    aofRasteriseBox(mask, a->face, &edges, i0, i1, j0, j1, size);
    return;
  }
  /* Spanning faces: per face, the box of the corners in front of its plane, opened towards
   * the side where an edge passes behind the plane (its projection runs off to infinity). */
  const AofProjected* corner[3] = {a, b, c};
  float halfSize = 0.5f * (float)size;
  for (uint face = 0u; face < 6u; ++face) {
    float cu[3], cv[3], cm[3];
    for (int k = 0; k < 3; ++k) aofFaceComponents(face, corner[k]->x, corner[k]->y, corner[k]->z, &cu[k], &cv[k], &cm[k]);
    if (!(cm[0] > 0.0f || cm[1] > 0.0f || cm[2] > 0.0f)) continue;
    float xMin = INFINITY, xMax = -INFINITY, yMin = INFINITY, yMax = -INFINITY;
    for (int k = 0; k < 3; ++k) {
      int l = k == 2 ? 0 : k + 1;
      if (cm[k] > 0.0f) {
        float x = aofTexelCoord(cu[k] / cm[k], halfSize), y = aofTexelCoord(cv[k] / cm[k], halfSize);
        xMin = fmin(xMin, x);
        xMax = fmax(xMax, x);
        yMin = fmin(yMin, y);
        yMax = fmax(yMax, y);
      }
      if ((cm[k] > 0.0f) != (cm[l] > 0.0f)) {
        /* where the edge crosses the plane through p: its direction there */
        float t = cm[k] / (cm[k] - cm[l]);
        float du = cu[k] + t * (cu[l] - cu[k]), dv = cv[k] + t * (cv[l] - cv[k]);
        if (!(du < 0.0f)) xMax = INFINITY;
        if (!(du > 0.0f)) xMin = -INFINITY;
        if (!(dv < 0.0f)) yMax = INFINITY;
        if (!(dv > 0.0f)) yMin = -INFINITY;
      }
    }
    if (aofClampBox(xMin, xMax, yMin, yMax, size, &i0, &i1, &j0, &j1)) continue;
    aofEdgesOnFace(n, face, size, &edges);
    aofRasteriseBox(mask, face, &edges, i0, i1, j0, j1, size);
  }
}

/* True when nothing of cluster `cluster` can change the coverage at p: its bounding sphere
 * projects into one face on a box that holds no texel centre or only covered ones, or (with
 * keepFacing < 0) its normal cone shows that every triangle faces away from p. Conservative. */
static bool aofClusterSkipped(AOF_MASK_SPACE const uint* mask, __global const AofCluster* cluster,
                              float px, float py, float pz, int keepFacing, uint size) {
  float qx = cluster->centreX - px, qy = cluster->centreY - py, qz = cluster->centreZ - pz;
  float rho = cluster->radius;
  float distance2 = qx * qx + qy * qy + qz * qz;
  if (!(distance2 > 1.0001f * rho * rho)) return false; /* p in or at the sphere */
  float distance = sqrt(distance2);
  if (keepFacing < 0 && cluster->sinSpread < 1.0f) {
    /* Every point x of the sphere is within asin(rho / |q|) of q's direction; with every unit
     * normal within asin(sinSpread) of the axis, (x - p).n > 0 for all when the margin holds. */
    float along = qx * cluster->axisX + qy * cluster->axisY + qz * cluster->axisZ;
    float sinSpread = cluster->sinSpread;
    if (along > sinSpread * distance + rho * (1.0f + sinSpread) + 1.0e-5f * (distance + rho)) return true;
  }
  float sinTheta = rho / distance;
  if (!(sinTheta < 0.5f)) return false;
  float theta = asin(sinTheta) * 1.0001f + 1.0e-6f;
  float ax = fabs(qx), ay = fabs(qy), az = fabs(qz);
  float cosPhi = fmax(ax, fmax(ay, az)) / distance, sinPhi = sqrt(fmax(0.0f, 1.0f - cosPhi * cosPhi));
  /* The gnomonic projection stretches arc length by at most 1 / cos^2 of the angle to the face
   * axis: the cap projects within theta / cos^2(phi + theta) of its centre's projection. */
  float cosBound = cosPhi * cos(theta) - sinPhi * sin(theta);
  if (!(cosBound > 0.3f)) return false;
  uint face;
  float u, v;
  aofFaceCoords(qx, qy, qz, &face, &u, &v);
  float reach = theta / (cosBound * cosBound) + 1.0e-5f;
  if (!(fabs(u) + reach < 1.0f && fabs(v) + reach < 1.0f)) return false;
  float halfSize = 0.5f * (float)size;
  float x = aofTexelCoord(u, halfSize), y = aofTexelCoord(v, halfSize), r = reach * halfSize;
  int i0, i1, j0, j1;
  if (aofClampBox(x - r, x + r, y - r, y + r, size, &i0, &i1, &j0, &j1)) return true;
  return aofBoxCovered(mask, face, i0, i1, j0, j1, size);
}

/* Loads cluster triangle k's corners, packed local vertex indices a | b << 8 | c << 16. */
#define AOF_CORNER(packed, k) (((packed) >> (8u * (k))) & 0xffu)

#ifdef AOF_POINT_PER_WORK_ITEM

/* The covered texels of one span of row bits, summed through the row's prefix table. */
static void aofReduceRows(const uint* mask, uint words, uint wordsPerRow, uint size,
                          __global const AofRowPrefix* rowPrefix, float* sum) {
  for (uint k = 0u; k < words; ++k) {
    uint bits = mask[k];
    uint row = k / wordsPerRow, column0 = 32u * (k - row * wordsPerRow);
    __global const AofRowPrefix* prefix = rowPrefix + row * (size + 1u) + column0;
    while (bits != 0u) {
      uint first = 31u - clz(bits & (0u - bits));
      uint above = ~bits & (0xffffffffu << first); /* clear bits at or above the span's start */
      uint end = above == 0u ? 32u : 31u - clz(above & (0u - above));
      bits = end == 32u ? 0u : bits & (0xffffffffu << end);
      AofRowPrefix from = prefix[first], to = prefix[end];
      sum[0] += to.Omega - from.Omega;
      sum[1] += to.upsilonX - from.upsilonX;
      sum[2] += to.upsilonY - from.upsilonY;
      sum[3] += to.upsilonZ - from.upsilonZ;
    }
  }
}

/* keepFacing: -1 keeps triangles with det < 0 only (closed oriented occluder, points outside
 * its hull), 0 keeps all. */
__kernel void aofRenderCoverage(__global const AofCluster* clusters, uint clusterCount,
                                __global const AofClusterVertex* vertices,
                                __global const uint* triangles, int keepFacing,
                                __global const AofSamplePoint* points, uint pointCount,
                                __global const AofRowPrefix* rowPrefix, uint cubeSize,
                                __global AofCoverage* coverage) {
  uint id = (uint)get_global_id(0);
  if (id >= pointCount) return;
  uint mask[AOF_MAX_COVERAGE_WORDS];
  uint words = AOF_COVERAGE_WORDS(cubeSize);
  for (uint k = 0u; k < words; ++k) mask[k] = 0u;
  float px = points[id].x, py = points[id].y, pz = points[id].z;
  float halfSize = 0.5f * (float)cubeSize;
  AofProjected projected[AOF_CLUSTER_MAX_VERTICES];
  for (uint m = 0u; m < clusterCount; ++m) {
    __global const AofCluster* cluster = clusters + m;
    if (aofClusterSkipped(mask, cluster, px, py, pz, keepFacing, cubeSize)) continue;
    uint vertexCount = cluster->vertexCount, triangleCount = cluster->triangleCount;
    __global const AofClusterVertex* clusterVertices = vertices + cluster->vertexOffset;
    for (uint v = 0u; v < vertexCount; ++v)
      projected[v] = aofProjectVertex(clusterVertices + v, px, py, pz, halfSize);
    __global const uint* clusterTriangles = triangles + cluster->triangleOffset;
    for (uint t = 0u; t < triangleCount; ++t) {
      uint packed = clusterTriangles[t];
      aofRasteriseTriangle(mask, &projected[AOF_CORNER(packed, 0u)], &projected[AOF_CORNER(packed, 1u)],
                           &projected[AOF_CORNER(packed, 2u)], keepFacing, cubeSize);
    }
  }
  /* Reduce span by span, in row order: deterministic for a given device. */
  float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  aofReduceRows(mask, words, AOF_COVERAGE_WORDS_PER_ROW(cubeSize), cubeSize, rowPrefix, sum);
  AofCoverage result;
  result.Omega = sum[0];
  result.upsilonX = sum[1];
  result.upsilonY = sum[2];
  result.upsilonZ = sum[3];
  coverage[id] = result;
}

#else /* one work-group per sample point */

__kernel __attribute__((reqd_work_group_size(AOF_LOCAL_SIZE, 1, 1))) void aofRenderCoverage(
    __global const AofCluster* clusters, uint clusterCount, __global const AofClusterVertex* vertices,
    __global const uint* triangles, int keepFacing, __global const AofSamplePoint* points,
    uint pointCount, __global const AofRowPrefix* rowPrefix, uint cubeSize,
    __global AofCoverage* coverage) {
  __local uint mask[AOF_MAX_COVERAGE_WORDS];
  __local AofProjected projected[AOF_CLUSTER_MAX_VERTICES];
  __local float partial[4 * AOF_LOCAL_SIZE];
  __local int skip;
  /* get_group_id leaves out the launch offset; get_global_id includes it */
  uint id = (uint)get_global_id(0) / AOF_LOCAL_SIZE, lane = (uint)get_local_id(0);
  uint pointIndex = min(id, pointCount - 1u);
  uint words = AOF_COVERAGE_WORDS(cubeSize);
  for (uint k = lane; k < words; k += AOF_LOCAL_SIZE) mask[k] = 0u;
  float px = points[pointIndex].x, py = points[pointIndex].y, pz = points[pointIndex].z;
  float halfSize = 0.5f * (float)cubeSize;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint m = 0u; m < clusterCount; ++m) {
    __global const AofCluster* cluster = clusters + m;
    if (lane == 0u) skip = aofClusterSkipped(mask, cluster, px, py, pz, keepFacing, cubeSize) ? 1 : 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    int skipped = skip;
    if (!skipped && lane < cluster->vertexCount)
      projected[lane] = aofProjectVertex(vertices + cluster->vertexOffset + lane, px, py, pz, halfSize);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (!skipped && lane < cluster->triangleCount) {
      uint packed = triangles[cluster->triangleOffset + lane];
      AofProjected a = projected[AOF_CORNER(packed, 0u)], b = projected[AOF_CORNER(packed, 1u)],
                   c = projected[AOF_CORNER(packed, 2u)];
      aofRasteriseTriangle(mask, &a, &b, &c, keepFacing, cubeSize);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  /* Each lane reduces whole rows (every lane the same rows for a given cube size), then a
   * fixed tree adds the lanes' sums: deterministic for a given device. */
  uint wordsPerRow = AOF_COVERAGE_WORDS_PER_ROW(cubeSize);
  float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (uint row = lane; row < 6u * cubeSize; row += AOF_LOCAL_SIZE) {
    for (uint w = 0u; w < wordsPerRow; ++w) {
      uint bits = mask[row * wordsPerRow + w];
      __global const AofRowPrefix* prefix = rowPrefix + row * (cubeSize + 1u) + 32u * w;
      while (bits != 0u) {
        uint first = 31u - clz(bits & (0u - bits));
        uint above = ~bits & (0xffffffffu << first);
        uint end = above == 0u ? 32u : 31u - clz(above & (0u - above));
        bits = end == 32u ? 0u : bits & (0xffffffffu << end);
        AofRowPrefix from = prefix[first], to = prefix[end];
        sum[0] += to.Omega - from.Omega;
        sum[1] += to.upsilonX - from.upsilonX;
        sum[2] += to.upsilonY - from.upsilonY;
        sum[3] += to.upsilonZ - from.upsilonZ;
      }
    }
  }
  for (int k = 0; k < 4; ++k) partial[4u * lane + (uint)k] = sum[k];
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint stride = AOF_LOCAL_SIZE / 2u; stride > 0u; stride >>= 1) {
    if (lane < stride)
      for (uint k = 0u; k < 4u; ++k) partial[4u * lane + k] += partial[4u * (lane + stride) + k];
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  if (lane == 0u && id < pointCount) {
    AofCoverage result;
    result.Omega = partial[0];
    result.upsilonX = partial[1];
    result.upsilonY = partial[2];
    result.upsilonZ = partial[3];
    coverage[id] = result;
  }
}

#endif
