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

/* floor and ceil of a small x (|x| < 2^24) from its truncation, exactly: PoCL's floor and
 * ceil are branchy library code. */
static inline int aofFloor(float x) {
  int t = (int)x;
  return t - (x < (float)t ? 1 : 0);
}
static inline int aofCeil(float x) {
  int t = (int)x;
  return t + (x > (float)t ? 1 : 0);
}
/* min and max without fmin's NaN rules (the operands are never NaN here): one instruction. */
static inline float aofMin(float a, float b) { return a < b ? a : b; }
static inline float aofMax(float a, float b) { return a > b ? a : b; }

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

/* The coverage bits: one 64-bit row per face row (faces of up to 64 texels), row r = face *
 * size + j, bit i = column i; AOF_MASK_ROWS rows with padding, so that 8 consecutive rows
 * can be read and written at once from any row of the cube. The work-item layout keeps
 * them in private memory as ulong; the work-group layout in local memory as pairs of 32-bit
 * words (low, high) for atomic_or, which OpenCL 1.2 has for 32 bits only. */
#define AOF_MASK_ROWS (6 * AOF_MAX_COVERAGE_FACE + 8)

#ifdef AOF_POINT_PER_WORK_ITEM
#define AOF_MASK_SPACE
typedef ulong AofMaskWord;
static inline ulong8 aofLoadRows8(const ulong* mask, uint row) { return vload8(0, mask + row); }
static inline ulong aofLoadRow(const ulong* mask, uint row) { return mask[row]; }
static inline void aofOrRows8(ulong* mask, uint row, ulong8 bits) {
  vstore8(vload8(0, mask + row) | bits, 0, mask + row);
}
#else
#define AOF_MASK_SPACE __local
typedef uint AofMaskWord;
static inline ulong aofLoadRow(__local const uint* mask, uint row) {
  return (ulong)mask[2u * row] | ((ulong)mask[2u * row + 1u] << 32);
}
static inline ulong8 aofLoadRows8(__local const uint* mask, uint row) {
  return (ulong8)(aofLoadRow(mask, row), aofLoadRow(mask, row + 1u), aofLoadRow(mask, row + 2u),
                  aofLoadRow(mask, row + 3u), aofLoadRow(mask, row + 4u), aofLoadRow(mask, row + 5u),
                  aofLoadRow(mask, row + 6u), aofLoadRow(mask, row + 7u));
}
static inline void aofOrRow(__local uint* mask, uint row, ulong bits) {
  if ((uint)bits != 0u) atomic_or(mask + 2u * row, (uint)bits);
  if ((uint)(bits >> 32) != 0u) atomic_or(mask + 2u * row + 1u, (uint)(bits >> 32));
}
static inline void aofOrRows8(__local uint* mask, uint row, ulong8 bits) {
  aofOrRow(mask, row, bits.s0);
  aofOrRow(mask, row + 1u, bits.s1);
  aofOrRow(mask, row + 2u, bits.s2);
  aofOrRow(mask, row + 3u, bits.s3);
  aofOrRow(mask, row + 4u, bits.s4);
  aofOrRow(mask, row + 5u, bits.s5);
  aofOrRow(mask, row + 6u, bits.s6);
  aofOrRow(mask, row + 7u, bits.s7);
}
#endif

/* Bits [first, last] of a row, 0 <= first <= last <= 63. */
static inline ulong aofSpanBits(int first, int last) {
  return (0xffffffffffffffffUL >> (uint)(63 - last)) & (0xffffffffffffffffUL << (uint)first);
}

/* The same per row, where first <= last; 0 elsewhere. Shift counts are taken modulo 64 in
 * OpenCL C, so the empty rows' counts are harmless before the final mask. */
static inline ulong8 aofSpanBits8(int8 first, int8 last) {
  ulong8 bits = ((ulong8)(0xffffffffffffffffUL) >> convert_ulong8(63 - last)) &
                ((ulong8)(0xffffffffffffffffUL) << convert_ulong8(first));
  return bits & as_ulong8(convert_long8(first <= last));
}

static inline int8 aofFloor8(float8 x) {
  int8 t = convert_int8(x); /* towards zero */
  return t + (x < convert_float8(t)); /* a true comparison is -1 */
}
static inline int8 aofCeil8(float8 x) {
  int8 t = convert_int8(x);
  return t - (x > convert_float8(t));
}

/* Row j0 + k in lane k. */
#define AOF_LANES8 ((int8)(0, 1, 2, 3, 4, 5, 6, 7))

/* True when every texel centre of box [i0, i1] x [j0, j1] of `face` is covered. */
static inline bool aofBoxCovered(AOF_MASK_SPACE const AofMaskWord* mask, uint face, int i0, int i1,
                                 int j0, int j1, uint size) {
  ulong bits = aofSpanBits(i0, i1);
  uint row0 = face * size;
  for (int j = j0; j <= j1; j += 8) {
    ulong8 rows = aofLoadRows8(mask, row0 + (uint)j);
    /* rows past j1 count as covered */
    long8 covered = ((rows & bits) == (ulong8)(bits)) | convert_long8(AOF_LANES8 > j1 - j);
    if (!all(covered)) return false;
  }
  return true;
}

/* Covers, eight rows at a time, the texel centres of box [i0, i1] x [j0, j1] of `face` where
 * all three edge functions are >= 0. Each edge bounds a row's span on one side: A > 0 from
 * its crossing t = -(B j + C) / A onwards, A < 0 up to it, A = 0 all or nothing. The lanes
 * compute exactly what a row at a time would. */
static void aofRasteriseBox(AOF_MASK_SPACE AofMaskWord* mask, uint face, const AofEdges* edges, int i0,
                            int i1, int j0, int j1, uint size) {
  float low = (float)i0 - 1.0f, high = (float)i1 + 1.0f;
  /* -1 / A: the same float, negated, for an edge and its negation */
  float negInverse[3];
  for (int k = 0; k < 3; ++k) negInverse[k] = edges->A[k] == 0.0f ? 0.0f : -1.0f / edges->A[k];
  uint row0 = face * size;
  for (int j = j0; j <= j1; j += 8) {
    float8 rowIndex = convert_float8((int8)(j) + AOF_LANES8);
    float8 from = (float8)(low), to = (float8)(high);
    for (int k = 0; k < 3; ++k) {
      float8 rowValue = edges->B[k] * rowIndex + edges->C[k];
      /* the crossing -(rowValue / A) is the same float for an edge and its negation */
      float8 t = rowValue * negInverse[k];
      float A = edges->A[k];
      if (A > 0.0f) from = select(from, t, t > from);
      else if (A < 0.0f) to = select(to, t, t < to);
      else to = select(to, (float8)(low), rowValue < 0.0f); /* parallel to the rows */
    }
    int8 first = max((int8)(i0), aofCeil8(select(from, (float8)(high), from > high)));
    int8 last = min((int8)(i1), aofFloor8(select(to, (float8)(low), to < low)));
    last = select(last, (int8)(i0 - 1), AOF_LANES8 > j1 - j); /* rows past the box: empty */
    aofOrRows8(mask, row0 + (uint)j, aofSpanBits8(first, last));
  }
}

/* Clamps a texel box to the face and says whether it is empty. */
static inline bool aofClampBox(float xMin, float xMax, float yMin, float yMax, uint size,
                               int* i0, int* i1, int* j0, int* j1) {
  float limit = (float)size;
  *i0 = aofCeil(aofMax(xMin - AOF_BOX_SLACK, -1.0f));
  *i1 = aofFloor(aofMin(xMax + AOF_BOX_SLACK, limit));
  *j0 = aofCeil(aofMax(yMin - AOF_BOX_SLACK, -1.0f));
  *j1 = aofFloor(aofMin(yMax + AOF_BOX_SLACK, limit));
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
static void aofRasteriseTriangle(AOF_MASK_SPACE AofMaskWord* mask, const AofProjected* a,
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
    if (aofClampBox(aofMin(a->texelX, aofMin(b->texelX, c->texelX)), aofMax(a->texelX, aofMax(b->texelX, c->texelX)),
                    aofMin(a->texelY, aofMin(b->texelY, c->texelY)), aofMax(a->texelY, aofMax(b->texelY, c->texelY)),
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

/* The texel box on `face` that holds the projection of the axis-aligned box [low, high]
 * (relative to p); false when the box does not reach the face. In a face's frame the box is
 * still axis-aligned: its extent along e_u, e_v, e_m comes from signed components of low and
 * high, and u = cu / cm is extreme at its corners, or unbounded where it crosses cm = 0. */
static bool aofBoxOnFace(const float* low, const float* high, uint face, uint size, int* i0,
                         int* i1, int* j0, int* j1) {
  float cuLow, cvLow, cmLow, cuHigh, cvHigh, cmHigh;
  aofFaceComponents(face, low[0], low[1], low[2], &cuLow, &cvLow, &cmLow);
  aofFaceComponents(face, high[0], high[1], high[2], &cuHigh, &cvHigh, &cmHigh);
  /* a negated component swaps the bounds */
  float t;
  if (cuLow > cuHigh) { t = cuLow; cuLow = cuHigh; cuHigh = t; }
  if (cvLow > cvHigh) { t = cvLow; cvLow = cvHigh; cvHigh = t; }
  if (cmLow > cmHigh) { t = cmLow; cmLow = cmHigh; cmHigh = t; }
  if (!(cmHigh > 0.0f)) return false;
  float uMin, uMax, vMin, vMax;
  if (cmLow > 0.0f) {
    uMin = cuLow / (cuLow >= 0.0f ? cmHigh : cmLow);
    uMax = cuHigh / (cuHigh >= 0.0f ? cmLow : cmHigh);
    vMin = cvLow / (cvLow >= 0.0f ? cmHigh : cmLow);
    vMax = cvHigh / (cvHigh >= 0.0f ? cmLow : cmHigh);
  } else {
    uMin = cuLow >= 0.0f ? cuLow / cmHigh : -INFINITY;
    uMax = cuHigh <= 0.0f ? cuHigh / cmHigh : INFINITY;
    vMin = cvLow >= 0.0f ? cvLow / cmHigh : -INFINITY;
    vMax = cvHigh <= 0.0f ? cvHigh / cmHigh : INFINITY;
  }
  float halfSize = 0.5f * (float)size;
  /* Slack for the rounding of these divisions against the vertices' own projections. */
  float slack = 1.0e-5f * halfSize;
  return !aofClampBox(aofTexelCoord(uMin, halfSize) - slack, aofTexelCoord(uMax, halfSize) + slack,
                      aofTexelCoord(vMin, halfSize) - slack, aofTexelCoord(vMax, halfSize) + slack, size, i0,
                      i1, j0, j1);
}

/* True when nothing of cluster `cluster` can change the coverage at p: on every face its
 * bounding box projects onto a texel box that holds no texel centre or only covered ones,
 * or (with keepFacing < 0) its normal cone shows that every triangle faces away from p.
 * Conservative. */
static bool aofClusterSkipped(AOF_MASK_SPACE const AofMaskWord* mask, __global const AofCluster* cluster,
                              float px, float py, float pz, int keepFacing, uint size) {
  float low[3] = {cluster->lowX - px, cluster->lowY - py, cluster->lowZ - pz};
  float high[3] = {cluster->highX - px, cluster->highY - py, cluster->highZ - pz};
  if (low[0] <= 0.0f && high[0] >= 0.0f && low[1] <= 0.0f && high[1] >= 0.0f && low[2] <= 0.0f &&
      high[2] >= 0.0f)
    return false; /* p in the box */
  if (keepFacing < 0 && cluster->sinSpread < 1.0f) {
    float qx = cluster->centreX - px, qy = cluster->centreY - py, qz = cluster->centreZ - pz;
    float rho = cluster->radius;
    float distance = sqrt(qx * qx + qy * qy + qz * qz);
    /* Every point x of the sphere has (x - p).axis >= along - rho and |x - p| <= |q| + rho;
     * with every unit normal n within asin(sinSpread) of the axis, (x - p).n > 0 for all when
     * the margin holds: every triangle faces away. */
    float along = qx * cluster->axisX + qy * cluster->axisY + qz * cluster->axisZ;
    float sinSpread = cluster->sinSpread;
    if (along > sinSpread * distance + rho * (1.0f + sinSpread) + 1.0e-5f * (distance + rho)) return true;
  }
  for (uint face = 0u; face < 6u; ++face) {
    int i0, i1, j0, j1;
    if (aofBoxOnFace(low, high, face, size, &i0, &i1, &j0, &j1) && !aofBoxCovered(mask, face, i0, i1, j0, j1, size))
      return false;
  }
  return true;
}

/* Clusters sorted by distance per sample point, up to this many (more: in their order). */
#define AOF_SORTED_CLUSTERS 256

/* Loads cluster triangle k's corners, packed local vertex indices a | b << 8 | c << 16. */
#define AOF_CORNER(packed, k) (((packed) >> (8u * (k))) & 0xffu)

/* Adds the covered texels of one row, span by span, through the row's prefix table. */
static inline void aofReduceRow(ulong bits, __global const AofRowPrefix* prefix, float* sum) {
  while (bits != 0UL) {
    uint first = 63u - (uint)clz(bits & (0UL - bits));
    ulong above = ~bits & (0xffffffffffffffffUL << first); /* clear bits from the span's start */
    uint end = above == 0UL ? 64u : 63u - (uint)clz(above & (0UL - above));
    bits = end == 64u ? 0UL : bits & (0xffffffffffffffffUL << end);
    AofRowPrefix from = prefix[first], to = prefix[end];
    sum[0] += to.Omega - from.Omega;
    sum[1] += to.upsilonX - from.upsilonX;
    sum[2] += to.upsilonY - from.upsilonY;
    sum[3] += to.upsilonZ - from.upsilonZ;
  }
}

#ifdef AOF_POINT_PER_WORK_ITEM

/* Point i sees the occluder's level pointLevels[i]; outsideHull: every point lies outside the
 * convex hull, so a closed oriented level needs only the triangles with det < 0. */
__kernel void aofRenderCoverage(__global const AofCluster* clusters, __global const AofClusterVertex* vertices,
                                __global const uint* triangles, __global const AofLevel* levels,
                                __global const uchar* pointLevels, uint outsideHull,
                                __global const AofSamplePoint* points, uint pointCount,
                                __global const AofRowPrefix* rowPrefix, uint cubeSize,
                                __global AofCoverage* coverage) {
  uint id = (uint)get_global_id(0);
  if (id >= pointCount) return;
  AofLevel level = levels[pointLevels[id]];
  clusters += level.clusterBegin;
  uint clusterCount = level.clusterCount;
  int keepFacing = outsideHull != 0u && level.closedSurface != 0u ? -1 : 0;
  ulong mask[AOF_MASK_ROWS];
  uint rows = 6u * cubeSize;
  for (uint r = 0u; r < rows + 8u; ++r) mask[r] = 0UL;
  float px = points[id].x, py = points[id].y, pz = points[id].z;
  float halfSize = 0.5f * (float)cubeSize;
  AofProjected projected[AOF_CLUSTER_MAX_VERTICES];
  /* Nearest clusters first: they cover most, and what they cover saturates, so that the
   * farther clusters are skipped whole (insertion sort of the distances to their spheres). */
  ushort order[AOF_SORTED_CLUSTERS];
  float distance[AOF_SORTED_CLUSTERS];
  uint sorted = clusterCount <= AOF_SORTED_CLUSTERS ? clusterCount : 0u;
  for (uint m = 0u; m < sorted; ++m) {
    __global const AofCluster* cluster = clusters + m;
    float dx = cluster->centreX - px, dy = cluster->centreY - py, dz = cluster->centreZ - pz;
    float d = sqrt(dx * dx + dy * dy + dz * dz) - cluster->radius;
    uint at = m;
    while (at > 0u && distance[at - 1u] > d) {
      distance[at] = distance[at - 1u];
      order[at] = order[at - 1u];
      --at;
    }
    distance[at] = d;
    order[at] = (ushort)m;
  }
  for (uint m = 0u; m < clusterCount; ++m) {
    __global const AofCluster* cluster = clusters + (sorted ? (uint)order[m] : m);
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
  for (uint r = 0u; r < rows; ++r) aofReduceRow(mask[r], rowPrefix + r * (cubeSize + 1u), sum);
  AofCoverage result;
  result.Omega = sum[0];
  result.upsilonX = sum[1];
  result.upsilonY = sum[2];
  result.upsilonZ = sum[3];
  coverage[id] = result;
}

#else /* one work-group per sample point */

__kernel __attribute__((reqd_work_group_size(AOF_LOCAL_SIZE, 1, 1))) void aofRenderCoverage(
    __global const AofCluster* clusters, __global const AofClusterVertex* vertices,
    __global const uint* triangles, __global const AofLevel* levels, __global const uchar* pointLevels,
    uint outsideHull, __global const AofSamplePoint* points, uint pointCount,
    __global const AofRowPrefix* rowPrefix, uint cubeSize, __global AofCoverage* coverage) {
  __local uint mask[2 * AOF_MASK_ROWS];
  __local AofProjected projected[AOF_CLUSTER_MAX_VERTICES];
  __local float partial[4 * AOF_LOCAL_SIZE];
  __local int skip;
  /* get_group_id leaves out the launch offset; get_global_id includes it */
  uint id = (uint)get_global_id(0) / AOF_LOCAL_SIZE, lane = (uint)get_local_id(0);
  uint pointIndex = min(id, pointCount - 1u);
  AofLevel level = levels[pointLevels[pointIndex]];
  clusters += level.clusterBegin;
  uint clusterCount = level.clusterCount;
  int keepFacing = outsideHull != 0u && level.closedSurface != 0u ? -1 : 0;
  uint rows = 6u * cubeSize;
  for (uint k = lane; k < 2u * (rows + 8u); k += AOF_LOCAL_SIZE) mask[k] = 0u;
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
  float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (uint r = lane; r < rows; r += AOF_LOCAL_SIZE) aofReduceRow(aofLoadRow(mask, r), rowPrefix + r * (cubeSize + 1u), sum);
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
