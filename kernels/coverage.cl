/* Depth-cube rendering and reduction (METHOD.md, Precomputation step 3).
 *
 * At each sample point p every triangle of the occluder is rasterised into a small cube map
 * around p: a texel is covered when the ray through its centre hits a triangle. Visibility is
 * binary, so the cube keeps coverage bits only (no depth), one 64-bit row per face row; the
 * covered texels are then reduced to Omega and the solid-angle weighted sum of their
 * directions, and the result stays on the device for the fit (fit.cl).
 *
 * The rasteriser is built for throughput (issue 12):
 *  - Edge functions need no projection and no clipping. With a, b, c the corners relative to
 *    p, the ray along d hits the triangle exactly when d lies in the cone they span:
 *    s (a x b).d >= 0, s (b x c).d >= 0, s (c x a).d >= 0 with s = sign det(a, b, c). On a
 *    cube face d = e_m + u e_u + v e_v, so each edge function is linear in the face's texel
 *    coordinates, with coefficients that are signed components of the edge's normal.
 *  - Each texel row of a face is covered in one span, bounded by each edge's crossing of the
 *    row, eight rows at a time (Masked Occlusion Culling's per-scanline masks, Hasselgren et
 *    al. 2016, exact where a look-up table of quantised edges would round).
 *  - Shared edges are watertight: without contraction to fma, b x a is bitwise -(a x b) and
 *    every later step is symmetric under negation, so a texel centre on an edge shared by two
 *    triangles is covered by at least one of them.
 *  - Triangles come in clusters (meshoptimizer meshlets) with a bounding box, sphere and
 *    normal cone. A cluster is skipped when its box projects, on every face, onto texels
 *    already covered or onto no texel centre (coverage saturates: Masked Occlusion Culling's
 *    early out), or, for a closed oriented occluder seen from outside its hull, when its
 *    normal cone shows every triangle faces away. Clusters are taken nearest first, so that
 *    what the near ones cover saturates early; past AOF_SORTED_CLUSTERS, their groups of
 *    AOF_CLUSTER_GROUP (consecutive in a Morton order, so near each other) are taken nearest
 *    first and tested before their clusters.
 *  - A hemisphere mode (self-occlusion, host/src/bake/self_occlusion.cpp): per point a normal n;
 *    the cube's lower half starts covered and only directions with n.d > 0 are reduced, and
 *    clusters and triangles on or below the plane through p are dropped (they reach no such
 *    direction).
 *  - Self-occlusion's shared far field (farPass, AofSelfCell): a cell's far pass renders, from
 *    its centre, the clusters wholly beyond its radius (as their simplified twins, level
 *    pointLevels[id]) over the directions any vertex of the cell may see, into the cell's mask;
 *    each vertex's near pass starts from that mask and renders the clusters reaching within
 *    the radius. Every cluster is in exactly one of the two.
 *  - A triangle seen edge-on (p within AOF_EDGE_ON of its plane, relative to its distance)
 *    covers nothing and is dropped: rounding could otherwise put its three edge functions on
 *    one side of the plane, a half-space.
 *  - On CPUs the triangles of a cluster are filtered sixteen at a time in vector registers:
 *    each corner's face and texel coordinates, the facing, the texel box and whether it holds
 *    a texel centre. Corners are projected per triangle, in SIMD, rather than once per vertex
 *    and gathered: the triangles are stored as corner soups in blocks of 16 for that.
 *  - A triangle whose corners project onto one face is bounded by their texel box; a box
 *    holding no texel centre, or only covered ones, costs a few comparisons. Triangles
 *    spanning faces are bounded per face by their corners in front of the face plane and the
 *    directions in which edges leave through it.
 *
 * Two work layouts, one source, chosen per device at build time:
 *  - AOF_POINT_PER_WORK_ITEM (CPUs): one work-item per sample point, the cube's bits in
 *    private memory, no barriers and no atomics;
 *  - otherwise (GPUs): one work-group per sample point, AOF_LOCAL_SIZE lanes share the
 *    cube's bits in local memory; lane k rasterises triangle k of each cluster (clusters have
 *    at most AOF_LOCAL_SIZE triangles), and the lanes reduce the bits together. */
#include "aof_device.h"

/* AOF_COVERAGE_STATS (a profiling build, AOF_COVERAGE_STATS=1 in the environment): counts of
 * what the work-item layout did, per level of detail, in `statistics`. */
#ifdef AOF_COVERAGE_STATS
#define AOF_COUNT(what) atomic_inc(statistics + AOF_STAT_COUNT * pointLevels[id] + (what))
#define AOF_COUNT_MORE(what, count) atomic_add(statistics + AOF_STAT_COUNT * pointLevels[id] + (what), (count))
#else
#define AOF_COUNT(what)
#define AOF_COUNT_MORE(what, count)
#endif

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

/* A triangle's three edge normals s (a x b), s (b x c), s (c x a), component by component:
 * x holds the three normals' x components, and so on. */
typedef struct {
  float3 x, y, z;
} AofEdgeNormals;

/* Its edge functions on one face, in texel coordinates, edge k in component k:
 * E_k(i, j) = A_k i + B_k j + C_k >= 0 for the texel centres the triangle covers. */
typedef struct {
  float3 A, B, C;
} AofEdges;

static inline AofEdges aofEdgesOnFace(const AofEdgeNormals* n, uint face, uint size) {
  float3 nu, nv, nm;
  switch (face) { /* aofFaceComponents, for the three normals at once */
    case 0u: nu = -n->z; nv = -n->y; nm = n->x; break;
    case 1u: nu = n->z; nv = -n->y; nm = -n->x; break;
    case 2u: nu = n->x; nv = n->z; nm = n->y; break;
    case 3u: nu = n->x; nv = -n->z; nm = -n->y; break;
    case 4u: nu = n->x; nv = -n->y; nm = n->z; break;
    default: nu = -n->x; nv = -n->y; nm = -n->z; break;
  }
  /* E = n.(e_m + u e_u + v e_v) with u = (2 i + 1) / size - 1, times size / 2 */
  AofEdges edges;
  edges.A = nu;
  edges.B = nv;
  edges.C = (0.5f * (float)size) * nm - (0.5f * (float)(size - 1u)) * (nu + nv);
  return edges;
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
    /* the box's uncovered texels; rows past j1 count as covered */
    ulong8 open = ~aofLoadRows8(mask, row0 + (uint)j) & (ulong8)(bits) &
                  as_ulong8(convert_long8(AOF_LANES8 <= j1 - j));
    ulong4 open4 = open.lo | open.hi;
    ulong2 open2 = open4.lo | open4.hi;
    if ((open2.x | open2.y) != 0UL) return false;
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
  /* -1 / A: the same float, negated, for an edge and its negation (0 where A = 0) */
  float3 A = edges->A;
  float3 negInverse = select((float3)(0.0f), -1.0f / A, A != 0.0f);
  /* each edge bounds a side: from below where A > 0, from above where A < 0 (lane masks of
   * -1 or 0, since a scalar comparison gives 1) */
  int3 below = A > 0.0f, above = A < 0.0f, parallel = A == 0.0f;
  uint row0 = face * size;
  for (int j = j0; j <= j1; j += 8) {
    float8 rowIndex = convert_float8((int8)(j) + AOF_LANES8);
    float8 from = (float8)(low), to = (float8)(high);
    float8 rowValue, t;
    /* the crossing -(rowValue / A) is the same float for an edge and its negation; an edge
     * parallel to the rows (A = 0) empties the rows outside it */
#define AOF_EDGE_ROWS(k)                                                                       \
    rowValue = edges->B.s##k * rowIndex + edges->C.s##k;                                        \
    t = rowValue * negInverse.s##k;                                                             \
    from = select(from, t, (t > from) & below.s##k);                                            \
    to = select(to, t, (t < to) & above.s##k);                                                  \
    to = select(to, (float8)(low), (rowValue < 0.0f) & parallel.s##k);
    AOF_EDGE_ROWS(0)
    AOF_EDGE_ROWS(1)
    AOF_EDGE_ROWS(2)
#undef AOF_EDGE_ROWS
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


/* A cluster's triangles are corner soups in blocks of AOF_SOUP_BLOCK: block b holds, for its
 * triangles t, a.x[t], a.y[t], a.z[t], b.x[t], ..., c.z[t] (9 runs of AOF_SOUP_BLOCK floats). */
#define AOF_SOUP_FLOATS (9 * AOF_SOUP_BLOCK)

/* Corner k (0, 1, 2) of triangle t of a cluster's soup, relative to p. */
static inline float3 aofCorner(__global const float* soup, uint t, uint k, float3 p) {
  __global const float* block = soup + (t / AOF_SOUP_BLOCK) * AOF_SOUP_FLOATS + t % AOF_SOUP_BLOCK;
  return (float3)(block[(3u * k) * AOF_SOUP_BLOCK], block[(3u * k + 1u) * AOF_SOUP_BLOCK],
                  block[(3u * k + 2u) * AOF_SOUP_BLOCK]) - p;
}

/* The edge normals s (a x b), s (b x c), s (c x a) of a triangle with s = sign det(a, b, c);
 * false for an edge-on triangle (det = 0) or one that keepFacing < 0 culls (det > 0). The
 * three cross products at once, each component the same expression as one at a time (for
 * the shared edges' bitwise negation). */
/* A point within AOF_EDGE_ON (relative to its distance) of a triangle's plane sees it edge-on:
 * its cone is flat and covers no direction, but rounding can give the three edge functions
 * one side of that plane each, which covers a half-space. det = a . (b x c) = N . a, N the
 * triangle's unnormalised normal, so |det| <= eps |N| max(|a|, |b|, |c|) says it. */
#define AOF_EDGE_ON 1.0e-5f
static inline bool aofEdgeOn(float3 a, float3 b, float3 c, float det) {
  float ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  float nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  float farthest = aofMax(a.x * a.x + a.y * a.y + a.z * a.z,
                     aofMax(b.x * b.x + b.y * b.y + b.z * b.z, c.x * c.x + c.y * c.y + c.z * c.z));
  return det * det <= AOF_EDGE_ON * AOF_EDGE_ON * (nx * nx + ny * ny + nz * nz) * farthest;
}

/* The edge normals, oriented by s = sign det(a, b, c); returns det. */
static inline float aofSignedEdgeNormals(float3 a, float3 b, float3 c, AofEdgeNormals* n) {
  float3 x = (float3)(a.x, b.x, c.x), y = (float3)(a.y, b.y, c.y), z = (float3)(a.z, b.z, c.z);
  float3 xNext = x.yzx, yNext = y.yzx, zNext = z.yzx; /* b, c, a */
  n->x = y * zNext - z * yNext;
  n->y = z * xNext - x * zNext;
  n->z = x * yNext - y * xNext;
  float det = a.x * n->x.y + a.y * n->y.y + a.z * n->z.y; /* a . (b x c) */
  if (det < 0.0f) {
    n->x = -n->x;
    n->y = -n->y;
    n->z = -n->z;
  }
  return det;
}

static inline bool aofEdgeNormals(float3 a, float3 b, float3 c, int keepFacing, AofEdgeNormals* n) {
  float det = aofSignedEdgeNormals(a, b, c, n);
  return !(det == 0.0f || (keepFacing < 0 && det > 0.0f) || aofEdgeOn(a, b, c, det));
}

/* A triangle whose corners project onto `face`, within texel box [i0, i1] x [j0, j1]. */
static void aofRasteriseOnFace(AOF_MASK_SPACE AofMaskWord* mask, float3 a, float3 b, float3 c, int keepFacing,
                               uint face, int i0, int i1, int j0, int j1, uint size) {
  AofEdgeNormals n;
  if (!aofEdgeNormals(a, b, c, keepFacing, &n)) return;
  AofEdges edges = aofEdgesOnFace(&n, face, size);
  aofRasteriseBox(mask, face, &edges, i0, i1, j0, j1, size);
}

/* A triangle spanning faces: per face it may enter (it is not wholly outside one of the four
 * planes that bound the face's pyramid), the box of the corners in front of the face's
 * plane, opened towards the side where an edge passes behind that plane (its projection runs
 * off to infinity there); a box already covered is skipped like a one-face triangle's. */
static void aofRasteriseSpanning(AOF_MASK_SPACE AofMaskWord* mask, float3 a, float3 b, float3 c, int keepFacing,
                                 uint size) {
  AofEdgeNormals n;
  if (!aofEdgeNormals(a, b, c, keepFacing, &n)) return;
  /* The three corners component by component (x holds a.x, b.x, c.x), and the next corner
   * of each (b, c, a): everything per face below is three lanes at once. */
  float3 x = (float3)(a.x, b.x, c.x), y = (float3)(a.y, b.y, c.y), z = (float3)(a.z, b.z, c.z);
  float halfSize = 0.5f * (float)size;
  for (uint face = 0u; face < 6u; ++face) {
    float3 cu, cv, cm;
    switch (face) { /* aofFaceComponents */
      case 0u: cu = -z; cv = -y; cm = x; break;
      case 1u: cu = z; cv = -y; cm = -x; break;
      case 2u: cu = x; cv = z; cm = y; break;
      case 3u: cu = x; cv = -z; cm = -y; break;
      case 4u: cu = x; cv = -y; cm = z; break;
      default: cu = -x; cv = -y; cm = -z; break;
    }
    int3 front = cm > 0.0f;
    if (!any(front)) continue;
    /* all corners beyond one bounding plane of the face's pyramid, cm = +-cu or cm = +-cv */
    if (all(cm - cu < 0.0f) || all(cm + cu < 0.0f) || all(cm - cv < 0.0f) || all(cm + cv < 0.0f)) continue;
    float3 px = (cu / cm + 1.0f) * halfSize - 0.5f, py = (cv / cm + 1.0f) * halfSize - 0.5f;
    px = select((float3)(NAN), px, front); /* fmin and fmax skip NaN: corners behind drop out */
    py = select((float3)(NAN), py, front);
    float xMin = fmin(px.x, fmin(px.y, px.z)), xMax = fmax(px.x, fmax(px.y, px.z));
    float yMin = fmin(py.x, fmin(py.y, py.z)), yMax = fmax(py.x, fmax(py.y, py.z));
    /* an edge from a corner in front to one behind the plane through p: the projection runs
     * off to infinity in the direction of the edge's point on that plane */
    float3 cuNext = cu.yzx, cvNext = cv.yzx, cmNext = cm.yzx;
    int3 crossing = front != (cmNext > 0.0f);
    if (any(crossing)) {
      float3 t = cm / (cm - cmNext);
      float3 du = cu + t * (cuNext - cu), dv = cv + t * (cvNext - cv);
      if (any(crossing & !(du < 0.0f))) xMax = INFINITY;
      if (any(crossing & !(du > 0.0f))) xMin = -INFINITY;
      if (any(crossing & !(dv < 0.0f))) yMax = INFINITY;
      if (any(crossing & !(dv > 0.0f))) yMin = -INFINITY;
    }
    int i0, i1, j0, j1;
    if (aofClampBox(xMin, xMax, yMin, yMax, size, &i0, &i1, &j0, &j1)) continue;
    if (aofBoxCovered(mask, face, i0, i1, j0, j1, size)) continue;
    AofEdges edges = aofEdgesOnFace(&n, face, size);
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

/* What a cluster's box relative to p and its normal cone decide before any projection:
 * -1 keep it (p lies in its box), 1 skip it (with keepFacing < 0, every triangle faces away
 * from p), 0 undecided. */
static inline int aofClusterVerdict(__global const AofCluster* cluster, const float* low, const float* high, float px,
                                    float py, float pz, int keepFacing) {
  if (low[0] <= 0.0f && high[0] >= 0.0f && low[1] <= 0.0f && high[1] >= 0.0f && low[2] <= 0.0f &&
      high[2] >= 0.0f)
    return -1;
  if (keepFacing < 0 && cluster->sinSpread < 1.0f) {
    float qx = cluster->centreX - px, qy = cluster->centreY - py, qz = cluster->centreZ - pz;
    float rho = cluster->radius;
    float distance = sqrt(qx * qx + qy * qy + qz * qz);
    /* Every point x of the sphere has (x - p).axis >= along - rho and |x - p| <= |q| + rho;
     * with every unit normal n within asin(sinSpread) of the axis, (x - p).n > 0 for all when
     * the margin holds: every triangle faces away. */
    float along = qx * cluster->axisX + qy * cluster->axisY + qz * cluster->axisZ;
    float sinSpread = cluster->sinSpread;
    if (along > sinSpread * distance + rho * (1.0f + sinSpread) + 1.0e-5f * (distance + rho)) return 1;
  }
  return 0;
}

/* True when nothing of cluster `cluster` can change the coverage at p: on every face its
 * bounding box projects onto a texel box that holds no texel centre or only covered ones,
 * or (with keepFacing < 0) its normal cone shows that every triangle faces away from p.
 * Conservative. */
static bool aofClusterSkipped(AOF_MASK_SPACE const AofMaskWord* mask, __global const AofCluster* cluster,
                              float px, float py, float pz, int keepFacing, uint size) {
  float low[3] = {cluster->lowX - px, cluster->lowY - py, cluster->lowZ - pz};
  float high[3] = {cluster->highX - px, cluster->highY - py, cluster->highZ - pz};
  int verdict = aofClusterVerdict(cluster, low, high, px, py, pz, keepFacing);
  if (verdict != 0) return verdict > 0;
  for (uint face = 0u; face < 6u; ++face) {
    int i0, i1, j0, j1;
    if (aofBoxOnFace(low, high, face, size, &i0, &i1, &j0, &j1) && !aofBoxCovered(mask, face, i0, i1, j0, j1, size))
      return false;
  }
  return true;
}


/* Clusters sorted by distance per sample point, up to this many (more: in their order). */
#define AOF_SORTED_CLUSTERS 256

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

/* The texels of depth-cube row r (face r / size, row r % size) whose centre direction d has
 * n.d + lift > 0 (d = e_m + u e_u + v e_v, unnormalised): with lift 0 the hemisphere around a
 * surface normal n (self-occlusion). n.d on a row is linear in the column (E = nu i + nv j +
 * C, as aofEdgesOnFace), so they are one span. */
static inline ulong aofHemisphereRow(float3 n, float lift, uint r, uint size) {
  float nu, nv, nm;
  aofFaceComponents(r / size, n.x, n.y, n.z, &nu, &nv, &nm);
  float rest = nv * (float)(r % size) + (0.5f * (float)size) * nm - (0.5f * (float)(size - 1u)) * (nu + nv);
  rest += (0.5f * (float)size) * lift; /* exact for lift 0 */
  int first = 0, last = (int)size - 1;
  if (nu == 0.0f) return rest > 0.0f ? aofSpanBits(first, last) : 0UL;
  float crossing = clamp(-rest / nu, -2.0f, (float)size + 1.0f); /* E > 0: i > crossing (nu > 0) */
  if (nu > 0.0f)
    first = max(aofFloor(crossing) + 1, first);
  else
    last = min(aofCeil(crossing) - 1, last);
  return first <= last ? aofSpanBits(first, last) : 0UL;
}

/* aofHemisphereRow for rows j .. j + 7 of `face` (rows past the face: any value), the same
 * arithmetic lane by lane. */
static inline ulong8 aofHemisphereRows8(float3 n, float lift, uint face, int j, uint size) {
  float nu, nv, nm;
  aofFaceComponents(face, n.x, n.y, n.z, &nu, &nv, &nm);
  float8 row = convert_float8((int8)(j) + AOF_LANES8);
  float8 rest = nv * row + (0.5f * (float)size) * nm - (0.5f * (float)(size - 1u)) * (nu + nv);
  rest += (0.5f * (float)size) * lift;
  ulong8 full = (ulong8)(aofSpanBits(0, (int)size - 1));
  if (nu == 0.0f) return full & as_ulong8(convert_long8(rest > 0.0f));
  float8 crossing = clamp(-rest / nu, -2.0f, (float)size + 1.0f);
  int8 first = (int8)(0), last = (int8)((int)size - 1);
  if (nu > 0.0f)
    first = max(aofFloor8(crossing) + 1, first);
  else
    last = min(aofCeil8(crossing) - 1, last);
  return aofSpanBits8(first, last);
}

/* Self-occlusion's pass (AOF_PASS_*) at a point, and its cell (AofSelfCell) where it has one. */
typedef struct {
  uint farPass;
  float centreX, centreY, centreZ, nearRadius, spread, reach;
} AofPass;

static inline AofPass aofPassAt(uint farPass, __global const AofSelfCell* cells, __global const uint* pointCells,
                                uint id) {
  AofPass pass = {farPass, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  if (farPass == AOF_PASS_WHOLE) return pass;
  uint cellIndex = farPass == AOF_PASS_NEAR ? pointCells[id] : id;
  if (cellIndex == AOF_NO_CELL) { /* a vertex alone in its cell: every cluster, itself */
    pass.farPass = AOF_PASS_WHOLE;
    return pass;
  }
  AofSelfCell cell = cells[cellIndex];
  pass.centreX = cell.centreX;
  pass.centreY = cell.centreY;
  pass.centreZ = cell.centreZ;
  pass.nearRadius = cell.nearRadius;
  pass.spread = cell.spread;
  pass.reach = cell.reach;
  return pass;
}

/* AOF_PASS_FAR's hemisphere: the directions some vertex of the cell may see. A vertex normal
 * n_v with |n_v - n| <= spread has n_v.w <= n.w + spread, so n.w <= -spread hides w from
 * every vertex; on a face |d| <= sqrt 3, so n.d + sqrt 3 spread > 0 keeps all the others. */
static inline float aofPassLift(const AofPass* pass) {
  return pass->farPass == AOF_PASS_FAR ? 1.7320509f * pass->spread * 1.0001f + 1.0e-6f : 0.0f;
}

/* True when a sphere (centre q, radius rho: a cluster's or a group's) can change nothing of
 * this pass: with a hemisphere, wholly on or below the plane through p (for AOF_PASS_FAR the
 * plane of every vertex of the cell: n_v.(x - v) <= n.(x - c) + spread |x - c| + reach); or
 * on the other side of the cell's near/far split (AOF_PASS_NEAR renders the clusters
 * reaching within nearRadius of the cell's centre, AOF_PASS_FAR all others; a group is
 * dropped from AOF_PASS_FAR only when wholly within). */
static inline bool aofSphereDropped(float qx, float qy, float qz, float rho, float px, float py, float pz,
                                    float3 normal, uint hemisphere, const AofPass* pass, bool group) {
  if (pass->farPass != AOF_PASS_WHOLE) { /* squared distances: no square root for most spheres */
    float ex = qx - pass->centreX, ey = qy - pass->centreY, ez = qz - pass->centreZ;
    float fromCentre2 = ex * ex + ey * ey + ez * ez, outer = pass->nearRadius + rho;
    if (pass->farPass == AOF_PASS_NEAR) {
      if (fromCentre2 > outer * outer) return true;
    } else if (group) {
      float inner = pass->nearRadius - rho;
      if (inner >= 0.0f && fromCentre2 <= inner * inner) return true;
    } else if (fromCentre2 <= outer * outer) {
      return true;
    }
  }
  if (hemisphere != 0u) {
    float dx = qx - px, dy = qy - py, dz = qz - pz;
    float lift = pass->farPass == AOF_PASS_FAR ? pass->spread * (sqrt(dx * dx + dy * dy + dz * dz) + rho) + pass->reach
                                               : 0.0f;
    if (normal.x * dx + normal.y * dy + normal.z * dz + rho + lift <= 0.0f) return true;
  }
  return false;
}


#ifdef AOF_POINT_PER_WORK_ITEM

/* ---- CPUs: the six faces in the lanes of one float8 (lanes 6 and 7 unused) ----
 * Per face lane, which axis e_u, e_v, e_m are along and whether negated (aofFaceComponents):
 * +x (-z, -y, x), -x (z, -y, -x), +y (x, z, y), -y (x, -z, -y), +z (x, -y, z), -z (-x, -y, -z). */
#define AOF_FACE_LANES ((int8)(0, 1, 2, 3, 4, 5, 6, 7))
#define AOF_U_AXIS ((int8)(2, 2, 0, 0, 0, 0, 0, 0))
#define AOF_U_NEGATED ((int8)(-1, 0, 0, 0, 0, -1, 0, 0))
#define AOF_V_AXIS ((int8)(1, 1, 2, 2, 1, 1, 1, 1))
#define AOF_V_NEGATED ((int8)(-1, -1, 0, -1, -1, -1, 0, 0))
#define AOF_M_AXIS ((int8)(0, 0, 1, 1, 2, 2, 2, 2))
#define AOF_M_NEGATED ((int8)(0, -1, 0, -1, 0, -1, 0, 0))
#define AOF_U_SIGN ((float8)(-1.0f, 1.0f, 1.0f, 1.0f, 1.0f, -1.0f, 1.0f, 1.0f))
#define AOF_V_SIGN ((float8)(-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, -1.0f, 1.0f, 1.0f))
#define AOF_M_SIGN ((float8)(1.0f, -1.0f, 1.0f, -1.0f, 1.0f, -1.0f, 1.0f, 1.0f))

/* Component of (x, y, z) along axis 0, 1 or 2, per lane. */
static inline float8 aofAxis8(int8 axis, float x, float y, float z) {
  return select(select((float8)(z), (float8)(y), axis == 1), (float8)(x), axis == 0);
}
static inline float8 aofMin8(float8 a, float8 b) { return select(a, b, b < a); }
static inline float8 aofMax8(float8 a, float8 b) { return select(a, b, b > a); }

/* aofClampBox on the six face lanes: the clamped boxes, and which are empty (-1). */
static inline int8 aofClampBoxes8(float8 xMin, float8 xMax, float8 yMin, float8 yMax, uint size, int8* i0,
                                  int8* i1, int8* j0, int8* j1) {
  float8 limit = (float8)((float)size);
  *i0 = max(aofCeil8(aofMax8(xMin - AOF_BOX_SLACK, (float8)(-1.0f))), 0);
  *i1 = min(aofFloor8(aofMin8(xMax + AOF_BOX_SLACK, limit)), (int)size - 1);
  *j0 = max(aofCeil8(aofMax8(yMin - AOF_BOX_SLACK, (float8)(-1.0f))), 0);
  *j1 = min(aofFloor8(aofMin8(yMax + AOF_BOX_SLACK, limit)), (int)size - 1);
  return (*i0 > *i1) | (*j0 > *j1);
}

/* Bit f set where lane f (f < 6) of m (0 or -1) is set. */
static inline uint aofFaceBits8(int8 m) {
  int8 weighted = m & (int8)(1, 2, 4, 8, 16, 32, 0, 0);
  int4 b = weighted.lo | weighted.hi;
  int2 c = b.lo | b.hi;
  return (uint)(c.x | c.y);
}

/* aofClusterSkipped with the six faces' boxes (aofBoxOnFace) in the lanes of a float8: the
 * same arithmetic lane by lane, without the per-face branches. */
static bool aofClusterSkipped8(const ulong* mask, __global const AofCluster* cluster, float px, float py, float pz,
                               int keepFacing, uint size) {
  float low[3] = {cluster->lowX - px, cluster->lowY - py, cluster->lowZ - pz};
  float high[3] = {cluster->highX - px, cluster->highY - py, cluster->highZ - pz};
  int verdict = aofClusterVerdict(cluster, low, high, px, py, pz, keepFacing);
  if (verdict != 0) return verdict > 0;
  float lowX = low[0], lowY = low[1], lowZ = low[2], highX = high[0], highY = high[1], highZ = high[2];
  /* a negated component swaps the bounds */
  float8 uLow = aofAxis8(AOF_U_AXIS, lowX, lowY, lowZ), uHigh = aofAxis8(AOF_U_AXIS, highX, highY, highZ);
  float8 vLow = aofAxis8(AOF_V_AXIS, lowX, lowY, lowZ), vHigh = aofAxis8(AOF_V_AXIS, highX, highY, highZ);
  float8 mLow = aofAxis8(AOF_M_AXIS, lowX, lowY, lowZ), mHigh = aofAxis8(AOF_M_AXIS, highX, highY, highZ);
  float8 cuLow = select(uLow, -uHigh, AOF_U_NEGATED), cuHigh = select(uHigh, -uLow, AOF_U_NEGATED);
  float8 cvLow = select(vLow, -vHigh, AOF_V_NEGATED), cvHigh = select(vHigh, -vLow, AOF_V_NEGATED);
  float8 cmLow = select(mLow, -mHigh, AOF_M_NEGATED), cmHigh = select(mHigh, -mLow, AOF_M_NEGATED);
  int8 inFront = cmLow > 0.0f;
  /* in front of the plane through p: u = cu / cm at the box's corners; reaching across it:
   * unbounded on the side where cu changes sign (aofBoxOnFace) */
  float8 uMin = cuLow / select(cmLow, cmHigh, (cuLow >= 0.0f) | ~inFront);
  uMin = select(uMin, (float8)(-INFINITY), ~inFront & (cuLow < 0.0f));
  float8 uMax = cuHigh / select(cmHigh, cmLow, (cuHigh >= 0.0f) & inFront);
  uMax = select(uMax, (float8)(INFINITY), ~inFront & (cuHigh > 0.0f));
  float8 vMin = cvLow / select(cmLow, cmHigh, (cvLow >= 0.0f) | ~inFront);
  vMin = select(vMin, (float8)(-INFINITY), ~inFront & (cvLow < 0.0f));
  float8 vMax = cvHigh / select(cmHigh, cmLow, (cvHigh >= 0.0f) & inFront);
  vMax = select(vMax, (float8)(INFINITY), ~inFront & (cvHigh > 0.0f));
  float halfSize = 0.5f * (float)size;
  float slack = 1.0e-5f * halfSize;
  int8 i0, i1, j0, j1;
  int8 empty = aofClampBoxes8((uMin + 1.0f) * halfSize - 0.5f - slack, (uMax + 1.0f) * halfSize - 0.5f + slack,
                              (vMin + 1.0f) * halfSize - 0.5f - slack, (vMax + 1.0f) * halfSize - 0.5f + slack,
                              size, &i0, &i1, &j0, &j1);
  uint faces = aofFaceBits8(~empty & (cmHigh > 0.0f));
  if (faces == 0u) return true;
  int boxI0[8], boxI1[8], boxJ0[8], boxJ1[8];
  vstore8(i0, 0, boxI0);
  vstore8(i1, 0, boxI1);
  vstore8(j0, 0, boxJ0);
  vstore8(j1, 0, boxJ1);
  while (faces != 0u) {
    uint face = 31u - clz(faces & (0u - faces));
    faces &= faces - 1u;
    if (!aofBoxCovered(mask, face, boxI0[face], boxI1[face], boxJ0[face], boxJ1[face], size)) return false;
  }
  return true;
}

/* aofRasteriseSpanning with the six faces' boxes in the lanes of a float8: the same
 * arithmetic lane by lane; then the faces with a box, in order. */
static void aofRasteriseSpanning8(ulong* mask, float3 a, float3 b, float3 c, const AofEdgeNormals* n, uint size) {
  /* each corner's e_u, e_v, e_m components on the six faces: the axis, times its sign
   * (exact, and the same bits as a negation) */
  float8 au = aofAxis8(AOF_U_AXIS, a.x, a.y, a.z) * AOF_U_SIGN, bu = aofAxis8(AOF_U_AXIS, b.x, b.y, b.z) * AOF_U_SIGN,
         cu = aofAxis8(AOF_U_AXIS, c.x, c.y, c.z) * AOF_U_SIGN;
  float8 av = aofAxis8(AOF_V_AXIS, a.x, a.y, a.z) * AOF_V_SIGN, bv = aofAxis8(AOF_V_AXIS, b.x, b.y, b.z) * AOF_V_SIGN,
         cv = aofAxis8(AOF_V_AXIS, c.x, c.y, c.z) * AOF_V_SIGN;
  float8 am = aofAxis8(AOF_M_AXIS, a.x, a.y, a.z) * AOF_M_SIGN, bm = aofAxis8(AOF_M_AXIS, b.x, b.y, b.z) * AOF_M_SIGN,
         cm = aofAxis8(AOF_M_AXIS, c.x, c.y, c.z) * AOF_M_SIGN;
  int8 frontA = am > 0.0f, frontB = bm > 0.0f, frontC = cm > 0.0f;
  int8 crossingAB = frontA ^ frontB, crossingBC = frontB ^ frontC, crossingCA = frontC ^ frontA;
  int8 crossing = crossingAB | crossingBC | crossingCA;
  int8 reached = (frontA | frontB | frontC) & (AOF_FACE_LANES < 6);
  /* A face none of whose edges crosses its plane has all corners in front or none: its box
   * is the corners' projections, and the clamp empties it when they lie off the face. With a
   * crossing the box opens towards infinity, so a face whose pyramid the corners all lie
   * beyond one plane of (cm = +-cu or cm = +-cv) is dropped first. */
  if (aofFaceBits8(reached & crossing) != 0u) {
    int8 outside = ((am - au < 0.0f) & (bm - bu < 0.0f) & (cm - cu < 0.0f)) |
                   ((am + au < 0.0f) & (bm + bu < 0.0f) & (cm + cu < 0.0f)) |
                   ((am - av < 0.0f) & (bm - bv < 0.0f) & (cm - cv < 0.0f)) |
                   ((am + av < 0.0f) & (bm + bv < 0.0f) & (cm + cv < 0.0f));
    reached &= ~(outside & crossing);
  }
  if (aofFaceBits8(reached) == 0u) return;
  float halfSize = 0.5f * (float)size;
  /* the corners in front of the face's plane bound the box */
  float8 scaleA = halfSize / am, scaleB = halfSize / bm, scaleC = halfSize / cm, centre = halfSize - 0.5f;
  float8 xa = au * scaleA + centre, ya = av * scaleA + centre;
  float8 xb = bu * scaleB + centre, yb = bv * scaleB + centre;
  float8 xc = cu * scaleC + centre, yc = cv * scaleC + centre;
  float8 xMin = (float8)(INFINITY), xMax = (float8)(-INFINITY), yMin = (float8)(INFINITY), yMax = (float8)(-INFINITY);
#define AOF_FRONT_CORNER(x, y, front)                      \
  xMin = select(xMin, aofMin8(xMin, x), front);           \
  xMax = select(xMax, aofMax8(xMax, x), front);           \
  yMin = select(yMin, aofMin8(yMin, y), front);           \
  yMax = select(yMax, aofMax8(yMax, y), front);
  AOF_FRONT_CORNER(xa, ya, frontA)
  AOF_FRONT_CORNER(xb, yb, frontB)
  AOF_FRONT_CORNER(xc, yc, frontC)
#undef AOF_FRONT_CORNER
  /* an edge from a corner in front to one behind the plane through p: the projection runs
   * off to infinity in the direction of the edge's point on that plane */
  if (aofFaceBits8(reached & crossing) != 0u) {
    int8 uUpper = 0, uLower = 0, vUpper = 0, vLower = 0;
#define AOF_CROSSING_EDGE(p, q, crossing)                       \
    {                                                           \
      float8 t = p##m / (p##m - q##m);                          \
      float8 du = p##u + t * (q##u - p##u), dv = p##v + t * (q##v - p##v); \
      uUpper |= crossing & ~(du < 0.0f);                        \
      uLower |= crossing & ~(du > 0.0f);                        \
      vUpper |= crossing & ~(dv < 0.0f);                        \
      vLower |= crossing & ~(dv > 0.0f);                        \
    }
    AOF_CROSSING_EDGE(a, b, crossingAB)
    AOF_CROSSING_EDGE(b, c, crossingBC)
    AOF_CROSSING_EDGE(c, a, crossingCA)
#undef AOF_CROSSING_EDGE
    xMax = select(xMax, (float8)(INFINITY), uUpper);
    xMin = select(xMin, (float8)(-INFINITY), uLower);
    yMax = select(yMax, (float8)(INFINITY), vUpper);
    yMin = select(yMin, (float8)(-INFINITY), vLower);
  }
  int8 i0, i1, j0, j1;
  int8 empty = aofClampBoxes8(xMin, xMax, yMin, yMax, size, &i0, &i1, &j0, &j1);
  uint faces = aofFaceBits8(reached & ~empty);
  if (faces == 0u) return;
  int boxI0[8], boxI1[8], boxJ0[8], boxJ1[8];
  vstore8(i0, 0, boxI0);
  vstore8(i1, 0, boxI1);
  vstore8(j0, 0, boxJ0);
  vstore8(j1, 0, boxJ1);
  while (faces != 0u) {
    uint face = 31u - clz(faces & (0u - faces));
    faces &= faces - 1u;
    if (aofBoxCovered(mask, face, boxI0[face], boxI1[face], boxJ0[face], boxJ1[face], size)) continue;
    AofEdges edges = aofEdgesOnFace(n, face, size);
    aofRasteriseBox(mask, face, &edges, boxI0[face], boxI1[face], boxJ0[face], boxJ1[face], size);
  }
}

/* ---- CPUs: AOF_FILTER_LANES triangles at a time ----
 * The filter's vector width is the device's native float width (8 on AVX2, 16 on AVX-512):
 * wider vectors than the registers spill and repack their masks (measured on AVX2: 744
 * instructions per 16 triangles at 16 lanes). */
#ifndef AOF_FILTER_LANES
#define AOF_FILTER_LANES 16
#endif
#if AOF_FILTER_LANES == 8
#define AOF_N(name) name##8
#define AOF_LANE_WEIGHTS ((int8)(1, 2, 4, 8, 16, 32, 64, 128))
#elif AOF_FILTER_LANES == 16
#define AOF_N(name) name##16
#define AOF_LANE_WEIGHTS ((aofIntN)(1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768))
#else
#error AOF_FILTER_LANES must be 8 or 16
#endif
#define AOF_ALL_LANES ((1u << AOF_FILTER_LANES) - 1u)
#if AOF_FILTER_LANES == 8
#define AOF_LANE_INDICES ((int8)(0, 1, 2, 3, 4, 5, 6, 7))
#else
#define AOF_LANE_INDICES ((int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#endif
typedef AOF_N(float) aofFloatN;
typedef AOF_N(int) aofIntN;
typedef AOF_N(long) aofLongN;
typedef AOF_N(ulong) aofUlongN;

/* Face, and texel coordinates on it, of AOF_FILTER_LANES directions, as aofFaceCoords gives them; the
 * lanes of a direction 0 get face 0 and no finite coordinates (their triangles are edge-on). */
static inline void aofProjectN(aofFloatN x, aofFloatN y, aofFloatN z, float halfSize, aofIntN* face, aofFloatN* tx,
                                aofFloatN* ty) {
  aofFloatN ax = fabs(x), ay = fabs(y), az = fabs(z);
  aofIntN isX = (ax >= ay) & (ax >= az);
  aofIntN isY = ~isX & (ay >= az);
  aofIntN negative = select(select(z < 0.0f, y < 0.0f, isY), x < 0.0f, isX);
  aofFloatN major = select(select(az, ay, isY), ax, isX);
  /* sc and tc of GL's Table 8.19: +x (-z, -y), -x (z, -y), +y (x, z), -y (x, -z), +z (x, -y),
   * -z (-x, -y) */
  aofFloatN sc = select(select(select(x, -x, negative), x, isY), select(-z, z, negative), isX);
  aofFloatN tc = select(-y, select(z, -z, negative), isY);
  *face = select(select((aofIntN)(4), (aofIntN)(2), isY), (aofIntN)(0), isX) + (negative & 1);
  /* one division per corner: the texel box has slack for the extra rounding */
  aofFloatN scale = halfSize / major;
  *tx = sc * scale + (halfSize - 0.5f);
  *ty = tc * scale + (halfSize - 0.5f);
}

static inline aofFloatN aofMinN(aofFloatN a, aofFloatN b) { return select(a, b, b < a); }
static inline aofFloatN aofMaxN(aofFloatN a, aofFloatN b) { return select(a, b, b > a); }
/* aofEdgeOn, AOF_FILTER_LANES triangles at a time (the same expressions lane by lane). */
static inline aofIntN aofEdgeOnN(aofFloatN ax, aofFloatN ay, aofFloatN az, aofFloatN bx, aofFloatN by, aofFloatN bz,
                                 aofFloatN cx, aofFloatN cy, aofFloatN cz, aofFloatN det) {
  aofFloatN ux = bx - ax, uy = by - ay, uz = bz - az, vx = cx - ax, vy = cy - ay, vz = cz - az;
  aofFloatN nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  aofFloatN farthest = aofMaxN(ax * ax + ay * ay + az * az, aofMaxN(bx * bx + by * by + bz * bz, cx * cx + cy * cy + cz * cz));
  return det * det <= AOF_EDGE_ON * AOF_EDGE_ON * (nx * nx + ny * ny + nz * nz) * farthest;
}
static inline aofIntN aofFloorN(aofFloatN x) {
  aofIntN t = AOF_N(convert_int)(x);
  return t + (x < AOF_N(convert_float)(t));
}
static inline aofIntN aofCeilN(aofFloatN x) {
  aofIntN t = AOF_N(convert_int)(x);
  return t - (x > AOF_N(convert_float)(t));
}

/* Rows row.s0 .. row.sf of the mask (indices within it). */
static inline aofUlongN aofGatherRowsN(const ulong* mask, aofIntN row) {
  int index[AOF_FILTER_LANES];
  ulong rows[AOF_FILTER_LANES];
  AOF_N(vstore)(row, 0, index);
  for (int k = 0; k < AOF_FILTER_LANES; ++k) rows[k] = mask[index[k]];
  return AOF_N(vload)(0, rows);
}

/* aofSpanBits, lane by lane (lanes with first > last: any value; shift counts are taken
 * modulo 64 in OpenCL C). */
static inline aofUlongN aofSpanBitsN(aofIntN first, aofIntN last) {
  return ((aofUlongN)(0xffffffffffffffffUL) >> AOF_N(convert_ulong)(63 - last)) &
         ((aofUlongN)(0xffffffffffffffffUL) << AOF_N(convert_ulong)(first));
}

/* Bit k set where lane k of m (0 or -1) is set. */
static inline uint aofLaneBitsN(aofIntN m) {
  aofIntN weighted = m & AOF_LANE_WEIGHTS;
#if AOF_FILTER_LANES == 16
  int8 halves = weighted.lo | weighted.hi;
#else
  int8 halves = weighted;
#endif
  int4 b = halves.lo | halves.hi;
  int2 c = b.lo | b.hi;
  return (uint)(c.x | c.y);
}

/* The row spans of AOF_FILTER_LANES one-face triangles (corners a, b, c relative to p, det(a, b, c) as
 * the filter computed it) in the first two rows of their boxes, exactly as aofEdgeNormals,
 * aofEdgesOnFace and aofRasteriseBox compute them one triangle at a time: the same
 * operations in the same order, lane by lane. Rows past a box come out empty. */
static void aofRasteriseLowBoxesN(aofFloatN ax, aofFloatN ay, aofFloatN az, aofFloatN bx, aofFloatN by, aofFloatN bz,
                                   aofFloatN cx, aofFloatN cy, aofFloatN cz, aofFloatN det, aofIntN face, aofIntN i0, aofIntN i1,
                                   aofIntN j0, aofIntN j1, uint size, aofUlongN* span0, aofUlongN* span1) {
  /* s (a x b), s (b x c), s (c x a) */
  aofFloatN nx[3], ny[3], nz[3];
  nx[0] = ay * bz - az * by;
  ny[0] = az * bx - ax * bz;
  nz[0] = ax * by - ay * bx;
  nx[1] = by * cz - bz * cy;
  ny[1] = bz * cx - bx * cz;
  nz[1] = bx * cy - by * cx;
  nx[2] = cy * az - cz * ay;
  ny[2] = cz * ax - cx * az;
  nz[2] = cx * ay - cy * ax;
  /* aofFaceComponents per lane as an axis times a sign, s folded in: a product with -1 is the
   * negation's bits, so each component is what aofEdgesOnFace computes */
  aofIntN isX = face < 2, isY = (face >> 1) == 1, negative = (face & 1) == 1;
  aofFloatN flip = select((aofFloatN)(1.0f), (aofFloatN)(-1.0f), det < 0.0f);
  aofFloatN uSign = select(flip, -flip, (face == 0) | (face == 5)), vSign = select(-flip, flip, face == 2);
  aofFloatN mSign = select(flip, -flip, negative);
  aofFloatN low = AOF_N(convert_float)(i0) - 1.0f, high = AOF_N(convert_float)(i1) + 1.0f;
  aofFloatN from[2] = {low, low}, to[2] = {high, high};
  float halfSize = 0.5f * (float)size, halfSizeLess = 0.5f * (float)(size - 1u);
  for (int k = 0; k < 3; ++k) {
    aofFloatN nu = select(nx[k], nz[k], isX) * uSign, nv = select(ny[k], nz[k], isY) * vSign;
    aofFloatN nm = select(select(nz[k], ny[k], isY), nx[k], isX) * mSign;
    aofFloatN A = nu, B = nv, C = halfSize * nm - halfSizeLess * (nu + nv);
    aofFloatN negInverse = select((aofFloatN)(0.0f), -1.0f / A, A != 0.0f);
    aofIntN below = A > 0.0f, above = A < 0.0f, parallel = A == 0.0f;
    for (int r = 0; r < 2; ++r) {
      aofFloatN rowValue = B * AOF_N(convert_float)(j0 + r) + C;
      aofFloatN t = rowValue * negInverse;
      from[r] = select(from[r], t, (t > from[r]) & below);
      to[r] = select(to[r], t, (t < to[r]) & above);
      to[r] = select(to[r], low, (rowValue < 0.0f) & parallel);
    }
  }
  aofIntN first0 = max(i0, aofCeilN(select(from[0], high, from[0] > high)));
  aofIntN last0 = min(i1, aofFloorN(select(to[0], low, to[0] < low)));
  aofIntN first1 = max(i0, aofCeilN(select(from[1], high, from[1] > high)));
  aofIntN last1 = min(i1, aofFloorN(select(to[1], low, to[1] < low)));
  last1 = select(last1, i0 - 1, j1 < j0 + 1); /* a one-row box */
  *span0 = aofSpanBitsN(first0, last0) & AOF_N(as_ulong)(AOF_N(convert_long)(first0 <= last0));
  *span1 = aofSpanBitsN(first1, last1) & AOF_N(as_ulong)(AOF_N(convert_long)(first1 <= last1));
}

/* Point i sees the occluder's level pointLevels[i]; outsideHull: every point lies outside the
 * convex hull, so a closed oriented level needs only the triangles with det < 0. */
__kernel void aofRenderCoverage(__global const AofCluster* clusters, __global const float* soup,
                                __global const AofLevel* levels, __global const uchar* pointLevels, uint outsideHull,
                                __global const AofSamplePoint* points, uint pointCount,
                                __global const AofRowPrefix* rowPrefix, uint cubeSize,
                                __global AofCoverage* coverage, __global uint* statistics,
                                __global const float* hemisphereNormals, uint hemisphere,
                                __global const AofCluster* groups, __global const AofSelfCell* cells,
                                __global const uint* pointCells, __global ulong* cellMasks, uint farPass) {
  uint id = (uint)get_global_id(0);
  if (id >= pointCount) return;
  AOF_COUNT(AOF_STAT_POINTS);
  AofLevel level = levels[pointLevels[id]];
  uint clusterBegin = level.clusterBegin;
  clusters += clusterBegin;
  uint clusterCount = level.clusterCount;
  int keepFacing = outsideHull != 0u && level.closedSurface != 0u ? -1 : 0;
  ulong mask[AOF_MASK_ROWS];
  uint rows = 6u * cubeSize;
  /* A hemisphere's lower half starts covered, so that what lies only there is skipped. */
  float3 normal = hemisphere != 0u ? vload3(0, hemisphereNormals + 4u * id) : (float3)(0.0f);
  AofPass pass = aofPassAt(farPass, cells, pointCells, id);
  float lift = aofPassLift(&pass);
  ulong fullRow = aofSpanBits(0, (int)cubeSize - 1);
  /* The hemisphere's rows, once: they start the mask and, with lift 0 wherever the kernel
   * reduces, bound the reduction. */
  ulong hemisphereRows[AOF_MASK_ROWS];
  if (hemisphere != 0u) /* eight rows at a time; a face's rows past its last are overwritten by the next face's */
    for (uint face = 0u; face < 6u; ++face)
      for (uint j = 0u; j < cubeSize; j += 8u)
        vstore8(aofHemisphereRows8(normal, lift, face, (int)j, cubeSize), 0, hemisphereRows + face * cubeSize + j);
  for (uint r = 0u; r < rows; ++r) {
    if (hemisphere == 0u) hemisphereRows[r] = fullRow;
    mask[r] = fullRow & ~hemisphereRows[r];
  }
  if (pass.farPass == AOF_PASS_NEAR) {
    __global const ulong* farMask = cellMasks + (size_t)pointCells[id] * rows;
    for (uint r = 0u; r < rows; ++r) mask[r] |= farMask[r];
  }
  for (uint r = rows; r < rows + 8u; ++r) mask[r] = 0UL;
  float px = points[id].x, py = points[id].y, pz = points[id].z;
  float3 p = (float3)(px, py, pz);
  float halfSize = 0.5f * (float)cubeSize;
  /* Nearest clusters first: they cover most, and what they cover saturates, so that the
   * farther clusters are skipped whole. Each cluster's rank is the number of clusters nearer
   * to p than it (or as near, earlier): AOF_FILTER_LANES ranks at a time, no data-dependent
   * branches (an insertion sort's shifting cost more than the clusters' whole test). */
  ushort order[AOF_SORTED_CLUSTERS];
  float distance[AOF_SORTED_CLUSTERS + AOF_FILTER_LANES];
  /* More clusters than that: their groups (AOF_CLUSTER_GROUP consecutive clusters, near each
   * other) nearest first instead, each group's clusters in their order. */
  uint groupFirst = clusterBegin / AOF_CLUSTER_GROUP;
  uint groupCount = (clusterBegin + clusterCount + AOF_CLUSTER_GROUP - 1u) / AOF_CLUSTER_GROUP - groupFirst;
  uint sorted = clusterCount <= AOF_SORTED_CLUSTERS ? clusterCount : 0u;
  uint sortedGroups = sorted == 0u && groupCount <= AOF_SORTED_CLUSTERS ? groupCount : 0u;
  /* A near pass keeps few clusters, most groups drop on their distance from the cell's
   * centre: sorting them all cost more than the order saved (the bunny: 0.63 -> 0.59 s). */
  if (pass.farPass == AOF_PASS_NEAR) sorted = sortedGroups = 0u;
  uint items = sorted != 0u ? sorted : sortedGroups;
  for (uint m = 0u; m < items; ++m) {
    __global const AofCluster* item = sorted != 0u ? clusters + m : groups + groupFirst + m;
    float dx = item->centreX - px, dy = item->centreY - py, dz = item->centreZ - pz;
    distance[m] = sqrt(dx * dx + dy * dy + dz * dz) - item->radius;
  }
  for (uint m = items; m < items + AOF_FILTER_LANES; ++m) distance[m] = INFINITY;
  for (uint m0 = 0u; m0 < items; m0 += AOF_FILTER_LANES) {
    aofFloatN own = AOF_N(vload)(0, distance + m0);
    aofIntN index = (aofIntN)((int)m0) + AOF_LANE_INDICES, rank = (aofIntN)(0);
    for (uint k = 0u; k < items; ++k) {
      float other = distance[k];
      rank -= (other < own) | ((other == own) & ((int)k < index)); /* a true comparison is -1 */
    }
    int ranks[AOF_FILTER_LANES];
    AOF_N(vstore)(rank, 0, ranks);
    uint lanes = min(items - m0, (uint)AOF_FILTER_LANES);
    for (uint k = 0u; k < lanes; ++k) order[ranks[k]] = (ushort)(m0 + k);
  }
  /* The filter's verdict on one cluster's triangles: face (6: spanning faces) and texel box. */
  int boxFace[AOF_CLUSTER_MAX_TRIANGLES], boxI0[AOF_CLUSTER_MAX_TRIANGLES], boxI1[AOF_CLUSTER_MAX_TRIANGLES],
      boxJ0[AOF_CLUSTER_MAX_TRIANGLES], boxJ1[AOF_CLUSTER_MAX_TRIANGLES];
  float slackLow = -AOF_BOX_SLACK, limit = (float)cubeSize;
  uint slots = sortedGroups != 0u ? sortedGroups * AOF_CLUSTER_GROUP : clusterCount;
  for (uint m = 0u; m < slots; ++m) {
    uint index = sorted != 0u ? (uint)order[m] : m; /* within the level */
    if (sorted == 0u) {
      /* Many clusters, a group at a time: a group wholly below the hemisphere's plane, or whose
       * bounds would be skipped, is skipped whole. */
      uint overall = sortedGroups != 0u ? (groupFirst + (uint)order[m / AOF_CLUSTER_GROUP]) * AOF_CLUSTER_GROUP +
                                             m % AOF_CLUSTER_GROUP
                                       : clusterBegin + m;
      if (m == 0u || overall % AOF_CLUSTER_GROUP == 0u) {
        __global const AofCluster* group = groups + overall / AOF_CLUSTER_GROUP;
        bool dropped = aofSphereDropped(group->centreX, group->centreY, group->centreZ, group->radius, px, py, pz,
                                        normal, hemisphere, &pass, true);
        if (dropped || aofClusterSkipped8(mask, group, px, py, pz, keepFacing, cubeSize)) {
          m = sortedGroups != 0u ? (m / AOF_CLUSTER_GROUP + 1u) * AOF_CLUSTER_GROUP - 1u
                                 : min((overall / AOF_CLUSTER_GROUP + 1u) * AOF_CLUSTER_GROUP - clusterBegin,
                                       clusterCount) - 1u;
          continue;
        }
      }
      if (overall < clusterBegin || overall >= clusterBegin + clusterCount) continue; /* a partial group */
      index = overall - clusterBegin;
    }
    __global const AofCluster* cluster = clusters + index;
    AOF_COUNT(AOF_STAT_CLUSTERS);
    if (aofSphereDropped(cluster->centreX, cluster->centreY, cluster->centreZ, cluster->radius, px, py, pz, normal,
                         hemisphere, &pass, false))
      continue; /* wholly below the hemisphere's plane, or the other pass's */
    if (aofClusterSkipped8(mask, cluster, px, py, pz, keepFacing, cubeSize)) continue;
    __global const float* clusterSoup = soup + cluster->soupOffset;
    uint triangleCount = cluster->triangleCount;
    AOF_COUNT(AOF_STAT_CLUSTERS_KEPT);
    AOF_COUNT_MORE(AOF_STAT_TRIANGLES, triangleCount);
    for (uint first = 0u; first < triangleCount; first += AOF_FILTER_LANES) {
      /* AOF_FILTER_LANES triangles from a soup block of AOF_SOUP_BLOCK */
      __global const float* corners =
          clusterSoup + (first / AOF_SOUP_BLOCK) * AOF_SOUP_FLOATS + first % AOF_SOUP_BLOCK;
      aofFloatN ax = AOF_N(vload)(0, corners) - px, ay = AOF_N(vload)(0, corners + AOF_SOUP_BLOCK) - py,
                az = AOF_N(vload)(0, corners + 2 * AOF_SOUP_BLOCK) - pz;
      aofFloatN bx = AOF_N(vload)(0, corners + 3 * AOF_SOUP_BLOCK) - px,
                by = AOF_N(vload)(0, corners + 4 * AOF_SOUP_BLOCK) - py,
                bz = AOF_N(vload)(0, corners + 5 * AOF_SOUP_BLOCK) - pz;
      aofFloatN cx = AOF_N(vload)(0, corners + 6 * AOF_SOUP_BLOCK) - px,
                cy = AOF_N(vload)(0, corners + 7 * AOF_SOUP_BLOCK) - py,
                cz = AOF_N(vload)(0, corners + 8 * AOF_SOUP_BLOCK) - pz;
      /* det(a, b, c) exactly as aofEdgeNormals computes it, so that both agree on every
       * triangle: edge-on ones (0) drop out, and a closed level's det > 0 ones. */
      aofFloatN det = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
      aofIntN kept = keepFacing < 0 ? det < 0.0f : det != 0.0f;
      AOF_COUNT(AOF_STAT_BLOCKS);
      if (aofLaneBitsN(kept) == 0u) { /* every triangle faces away (or is degenerate padding) */
        AOF_COUNT(AOF_STAT_BLOCKS_AWAY);
        continue;
      }
      kept &= ~aofEdgeOnN(ax, ay, az, bx, by, bz, cx, cy, cz, det);
      /* A triangle on or below the hemisphere's plane reaches no direction of it (exact); for
       * AOF_PASS_FAR, on or below every vertex's plane (aofSphereDropped; convex in x, so the
       * corners decide). */
      if (hemisphere != 0u && pass.farPass == AOF_PASS_FAR)
        kept &= (normal.x * ax + normal.y * ay + normal.z * az + pass.spread * sqrt(ax * ax + ay * ay + az * az) +
                     pass.reach > 0.0f) |
                (normal.x * bx + normal.y * by + normal.z * bz + pass.spread * sqrt(bx * bx + by * by + bz * bz) +
                     pass.reach > 0.0f) |
                (normal.x * cx + normal.y * cy + normal.z * cz + pass.spread * sqrt(cx * cx + cy * cy + cz * cz) +
                     pass.reach > 0.0f);
      else if (hemisphere != 0u)
        kept &= (normal.x * ax + normal.y * ay + normal.z * az > 0.0f) |
                (normal.x * bx + normal.y * by + normal.z * bz > 0.0f) |
                (normal.x * cx + normal.y * cy + normal.z * cz > 0.0f);
      if (aofLaneBitsN(kept) == 0u) continue; /* every triangle left is edge-on or below the plane */
      aofIntN face0, face1, face2;
      aofFloatN x0, y0, x1, y1, x2, y2;
      aofProjectN(ax, ay, az, halfSize, &face0, &x0, &y0);
      aofProjectN(bx, by, bz, halfSize, &face1, &x1, &y1);
      aofProjectN(cx, cy, cz, halfSize, &face2, &x2, &y2);
      aofIntN oneFace = (face0 == face1) & (face0 == face2);
      aofIntN i0 = max(aofCeilN(aofMaxN(aofMinN(x0, aofMinN(x1, x2)) + slackLow, (aofFloatN)(-1.0f))), 0);
      aofIntN i1 = min(aofFloorN(aofMinN(aofMaxN(x0, aofMaxN(x1, x2)) - slackLow, (aofFloatN)(limit))), (int)cubeSize - 1);
      aofIntN j0 = max(aofCeilN(aofMaxN(aofMinN(y0, aofMinN(y1, y2)) + slackLow, (aofFloatN)(-1.0f))), 0);
      aofIntN j1 = min(aofFloorN(aofMinN(aofMaxN(y0, aofMaxN(y1, y2)) - slackLow, (aofFloatN)(limit))), (int)cubeSize - 1);
      aofIntN onFace = oneFace & (i0 <= i1) & (j0 <= j1) & kept;
      uint lanes = triangleCount - first;
      uint candidates =
          aofLaneBitsN(onFace | (~oneFace & kept)) & (lanes >= AOF_FILTER_LANES ? AOF_ALL_LANES : (1u << lanes) - 1u);
      if (candidates == 0u) continue; /* no box holds a texel centre */
      /* Boxes of one or two rows, the most common by far, are done here sixteen at a time:
       * those already covered drop out, the others are rasterised with the same arithmetic as
       * aofRasteriseBox (so shared edges stay watertight against triangles done one at a time). */
      aofIntN lowBox = onFace & (j1 - j0 <= 1);
      uint lowBoxes = aofLaneBitsN(lowBox) & candidates;
      if (lowBoxes != 0u) {
        /* every lane reads inside the mask, whatever its box (empty or from a degenerate corner) */
        aofIntN row = clamp(face0, 0, 5) * (int)cubeSize + clamp(j0, 0, (int)cubeSize - 1);
        aofIntN next = row + clamp(j1 - j0, 0, 1);
        aofUlongN first = aofGatherRowsN(mask, row), second = aofGatherRowsN(mask, next);
        aofUlongN bits = aofSpanBitsN(i0, i1);
        aofLongN covered = ((first & bits) == bits) & ((second & bits) == bits);
        lowBoxes &= ~aofLaneBitsN(AOF_N(convert_int)(covered));
        candidates &= ~aofLaneBitsN(lowBox);
        AOF_COUNT(AOF_STAT_LOW_BLOCKS);
        AOF_COUNT_MORE(AOF_STAT_LOW_RASTERISED, popcount(lowBoxes));
        if (lowBoxes != 0u) {
          aofUlongN span0, span1;
          aofRasteriseLowBoxesN(ax, ay, az, bx, by, bz, cx, cy, cz, det, face0, i0, i1, j0, j1, cubeSize, &span0,
                                 &span1);
          ulong rowBits[2 * AOF_FILTER_LANES];
          int rowIndex[2 * AOF_FILTER_LANES];
          AOF_N(vstore)(span0, 0, rowBits);
          AOF_N(vstore)(span1, 1, rowBits);
          AOF_N(vstore)(row, 0, rowIndex);
          AOF_N(vstore)(row + 1, 1, rowIndex);
          while (lowBoxes != 0u) {
            uint lane = 31u - clz(lowBoxes & (0u - lowBoxes));
            lowBoxes &= lowBoxes - 1u;
            mask[rowIndex[lane]] |= rowBits[lane];
            mask[rowIndex[AOF_FILTER_LANES + lane]] |= rowBits[AOF_FILTER_LANES + lane];
          }
        }
      }
      if (candidates == 0u) continue; /* every box done sixteen at a time */
      AOF_N(vstore)(select((aofIntN)(6), face0, oneFace), 0, boxFace + first);
      AOF_N(vstore)(i0, 0, boxI0 + first);
      AOF_N(vstore)(i1, 0, boxI1 + first);
      AOF_N(vstore)(j0, 0, boxJ0 + first);
      AOF_N(vstore)(j1, 0, boxJ1 + first);
      /* The candidates, one at a time. */
      while (candidates != 0u) {
        uint lane = 31u - clz(candidates & (0u - candidates));
        candidates &= candidates - 1u;
        uint t = first + lane;
        float3 a = aofCorner(clusterSoup, t, 0u, p), b = aofCorner(clusterSoup, t, 1u, p),
               c = aofCorner(clusterSoup, t, 2u, p);
        uint face = (uint)boxFace[t];
        /* the filter kept it: facing, not edge-on (the same det and test as aofEdgeNormals) */
        AofEdgeNormals n;
        if (face == 6u) {
          AOF_COUNT(AOF_STAT_SPANNING);
          aofSignedEdgeNormals(a, b, c, &n);
          aofRasteriseSpanning8(mask, a, b, c, &n, cubeSize);
        } else if (!aofBoxCovered(mask, face, boxI0[t], boxI1[t], boxJ0[t], boxJ1[t], cubeSize)) {
          AOF_COUNT(AOF_STAT_RASTERISED);
          AOF_COUNT_MORE(AOF_STAT_ROWS, boxJ1[t] - boxJ0[t] + 1);
          aofSignedEdgeNormals(a, b, c, &n);
          AofEdges edges = aofEdgesOnFace(&n, face, cubeSize);
          aofRasteriseBox(mask, face, &edges, boxI0[t], boxI1[t], boxJ0[t], boxJ1[t], cubeSize);
        } else {
          AOF_COUNT(AOF_STAT_COVERED);
        }
      }
    }
  }
  if (pass.farPass == AOF_PASS_FAR) { /* the cell's far mask, for its vertices' AOF_PASS_NEAR */
    __global ulong* farMask = cellMasks + (size_t)id * rows;
    for (uint r = 0u; r < rows; ++r) farMask[r] = mask[r];
    return;
  }
  /* Reduce span by span, in row order: deterministic for a given device. */
  float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (uint r = 0u; r < rows; ++r)
    aofReduceRow(mask[r] & hemisphereRows[r],
                 rowPrefix + r * (cubeSize + 1u), sum);
  AofCoverage result;
  result.Omega = sum[0];
  result.upsilonX = sum[1];
  result.upsilonY = sum[2];
  result.upsilonZ = sum[3];
  coverage[id] = result;
}

#else /* one work-group per sample point */

/* One triangle on one lane: its corners' faces and texel coordinates, the facing (closed
 * occluder: on every face det < 0 is a counter-clockwise projection in texel coordinates),
 * the box, the saturated box, then the edges. */
static void aofRasteriseTriangle(AOF_MASK_SPACE AofMaskWord* mask, float3 a, float3 b, float3 c, int keepFacing,
                                 uint size) {
  float halfSize = 0.5f * (float)size;
  uint faceA, faceB, faceC;
  float ua, va, ub, vb, uc, vc;
  aofFaceCoords(a.x, a.y, a.z, &faceA, &ua, &va);
  aofFaceCoords(b.x, b.y, b.z, &faceB, &ub, &vb);
  aofFaceCoords(c.x, c.y, c.z, &faceC, &uc, &vc);
  if (faceA != faceB || faceA != faceC) {
    aofRasteriseSpanning(mask, a, b, c, keepFacing, size);
    return;
  }
  float xa = aofTexelCoord(ua, halfSize), ya = aofTexelCoord(va, halfSize);
  float xb = aofTexelCoord(ub, halfSize), yb = aofTexelCoord(vb, halfSize);
  float xc = aofTexelCoord(uc, halfSize), yc = aofTexelCoord(vc, halfSize);
  if (keepFacing < 0 && !((xb - xa) * (yc - ya) - (yb - ya) * (xc - xa) > 0.0f)) return;
  int i0, i1, j0, j1;
  if (aofClampBox(aofMin(xa, aofMin(xb, xc)), aofMax(xa, aofMax(xb, xc)), aofMin(ya, aofMin(yb, yc)),
                  aofMax(ya, aofMax(yb, yc)), size, &i0, &i1, &j0, &j1))
    return;
  if (aofBoxCovered(mask, faceA, i0, i1, j0, j1, size)) return;
  aofRasteriseOnFace(mask, a, b, c, keepFacing, faceA, i0, i1, j0, j1, size);
}

__kernel __attribute__((reqd_work_group_size(AOF_LOCAL_SIZE, 1, 1))) void aofRenderCoverage(
    __global const AofCluster* clusters, __global const float* soup, __global const AofLevel* levels,
    __global const uchar* pointLevels, uint outsideHull, __global const AofSamplePoint* points, uint pointCount,
    __global const AofRowPrefix* rowPrefix, uint cubeSize, __global AofCoverage* coverage,
    __global uint* statistics, __global const float* hemisphereNormals, uint hemisphere,
    __global const AofCluster* groups, __global const AofSelfCell* cells, __global const uint* pointCells,
    __global ulong* cellMasks, uint farPass) {
  __local uint mask[2 * AOF_MASK_ROWS];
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
  float3 normal = hemisphere != 0u ? vload3(0, hemisphereNormals + 4u * pointIndex) : (float3)(0.0f);
  AofPass pass = aofPassAt(farPass, cells, pointCells, pointIndex);
  float lift = aofPassLift(&pass);
  ulong fullRow = aofSpanBits(0, (int)cubeSize - 1);
  for (uint r = lane; r < rows + 8u; r += AOF_LOCAL_SIZE) {
    ulong bits = hemisphere != 0u && r < rows ? fullRow & ~aofHemisphereRow(normal, lift, r, cubeSize) : 0UL;
    if (pass.farPass == AOF_PASS_NEAR && r < rows) bits |= cellMasks[(size_t)pointCells[pointIndex] * rows + r];
    mask[2u * r] = (uint)bits;
    mask[2u * r + 1u] = (uint)(bits >> 32);
  }
  float px = points[pointIndex].x, py = points[pointIndex].y, pz = points[pointIndex].z;
  float3 p = (float3)(px, py, pz);
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint m = 0u; m < clusterCount; ++m) {
    __global const AofCluster* cluster = clusters + m;
    if (lane == 0u)
      skip = aofSphereDropped(cluster->centreX, cluster->centreY, cluster->centreZ, cluster->radius, px, py, pz,
                              normal, hemisphere, &pass, false) ||
                     aofClusterSkipped(mask, cluster, px, py, pz, keepFacing, cubeSize)
                 ? 1
                 : 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (!skip && lane < cluster->triangleCount) {
      __global const float* clusterSoup = soup + cluster->soupOffset;
      float3 a = aofCorner(clusterSoup, lane, 0u, p), b = aofCorner(clusterSoup, lane, 1u, p),
             c = aofCorner(clusterSoup, lane, 2u, p);
      /* a triangle on or below the hemisphere's plane reaches no direction of it (exact); for
       * AOF_PASS_FAR, every vertex's plane (as the work-item layout) */
      float up = pass.farPass == AOF_PASS_FAR ? pass.spread : 0.0f, reach = pass.farPass == AOF_PASS_FAR ? pass.reach : 0.0f;
      if (hemisphere == 0u || dot(normal, a) + up * length(a) + reach > 0.0f ||
          dot(normal, b) + up * length(b) + reach > 0.0f || dot(normal, c) + up * length(c) + reach > 0.0f)
        aofRasteriseTriangle(mask, a, b, c, keepFacing, cubeSize);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  /* Each lane reduces whole rows (every lane the same rows for a given cube size), then a
   * fixed tree adds the lanes' sums: deterministic for a given device. */
  if (pass.farPass == AOF_PASS_FAR) { /* the cell's far mask, for its vertices' AOF_PASS_NEAR */
    if (id < pointCount)
      for (uint r = lane; r < rows; r += AOF_LOCAL_SIZE) cellMasks[(size_t)id * rows + r] = aofLoadRow(mask, r);
    return;
  }
  float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (uint r = lane; r < rows; r += AOF_LOCAL_SIZE)
    aofReduceRow(hemisphere != 0u ? aofLoadRow(mask, r) & aofHemisphereRow(normal, 0.0f, r, cubeSize) : aofLoadRow(mask, r),
                 rowPrefix + r * (cubeSize + 1u), sum);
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
