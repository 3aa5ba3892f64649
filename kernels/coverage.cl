/* Depth-cube rendering and reduction (METHOD.md, Precomputation step 3).
 * One work-item per sample point: every triangle of the occluder is rasterised into a small
 * cube map around the point, texel centres sampled (a texel is covered when the ray through
 * its centre hits a triangle), and the covered texels are reduced to Omega and the
 * solid-angle-weighted sum of their directions. Visibility is binary, so the cube keeps
 * coverage bits only: no depth test is needed for Omega and Upsilon. */
#include "aof_device.h"

#define AOF_MAX_POLYGON 8 /* a triangle clipped by a face's four planes has at most 7 vertices */

/* Lexicographic order of two points; makes the shared edge of two triangles set up with
 * bitwise-identical (negated) coefficients in both, so adjacent triangles leave no gaps. */
static inline bool aofPointBefore(float ax, float ay, float bx, float by) {
  return ax < bx || (ax == bx && ay < by);
}

/* Sets the coverage bit of every texel centre of `face` inside the convex polygon (u, v).
 * Edge k is E_k(u, v) = A_k u + B_k v + C_k >= 0 inside (edges inclusive). Texel by texel:
 * most triangles cover a few texels, where per-row span setup measured 11% slower. */
static void aofRasterisePolygon(uint* mask, uint face, const float* pu, const float* pv,
                                int count, uint size) {
  float umin = pu[0], umax = pu[0], vmin = pv[0], vmax = pv[0];
  float twiceArea = 0.0f;
  for (int k = 0; k < count; ++k) {
    int next = k + 1 == count ? 0 : k + 1;
    umin = fmin(umin, pu[k]);
    umax = fmax(umax, pu[k]);
    vmin = fmin(vmin, pv[k]);
    vmax = fmax(vmax, pv[k]);
    twiceArea += pu[k] * pv[next] - pu[next] * pv[k];
  }
  if (twiceArea == 0.0f) return;
  float halfSize = 0.5f * (float)size;
  int i0 = max((int)ceil((umin + 1.0f) * halfSize - 0.5f), 0);
  int i1 = min((int)floor((umax + 1.0f) * halfSize - 0.5f), (int)size - 1);
  int j0 = max((int)ceil((vmin + 1.0f) * halfSize - 0.5f), 0);
  int j1 = min((int)floor((vmax + 1.0f) * halfSize - 0.5f), (int)size - 1);
  if (i0 > i1 || j0 > j1) return;
  float orientation = twiceArea > 0.0f ? 1.0f : -1.0f;
  float edgeA[AOF_MAX_POLYGON], edgeB[AOF_MAX_POLYGON], edgeC[AOF_MAX_POLYGON];
  for (int k = 0; k < count; ++k) {
    int next = k + 1 == count ? 0 : k + 1;
    bool forward = aofPointBefore(pu[k], pv[k], pu[next], pv[next]);
    float fromU = forward ? pu[k] : pu[next], fromV = forward ? pv[k] : pv[next];
    float toU = forward ? pu[next] : pu[k], toV = forward ? pv[next] : pv[k];
    float sign = forward ? orientation : -orientation;
    /* (to - from) x (p - from) = A u + B v + C */
    float A = -(toV - fromV), B = toU - fromU;
    edgeA[k] = sign * A;
    edgeB[k] = sign * B;
    edgeC[k] = -sign * (A * fromU + B * fromV);
  }
  uint wordsPerRow = AOF_COVERAGE_WORDS_PER_ROW(size);
  for (int j = j0; j <= j1; ++j) {
    float v = aofTexelCentreCoord((uint)j, size);
    uint* row = mask + (face * size + (uint)j) * wordsPerRow;
    for (int i = i0; i <= i1; ++i) {
      float u = aofTexelCentreCoord((uint)i, size);
      bool inside = true;
      for (int k = 0; k < count; ++k) inside = inside && edgeA[k] * u + edgeB[k] * v + edgeC[k] >= 0.0f;
      row[i >> 5] |= (inside ? 1u : 0u) << (uint)(i & 31);
    }
  }
}

/* Projects a polygon lying inside face's frustum onto that face and rasterises it. */
static void aofProjectAndRasterise(uint* mask, uint face, const float* px, const float* py,
                                   const float* pz, int count, uint size) {
  float pu[AOF_MAX_POLYGON], pv[AOF_MAX_POLYGON];
  for (int k = 0; k < count; ++k) {
    uint vertexFace;
    aofFaceCoords(px[k], py[k], pz[k], &vertexFace, &pu[k], &pv[k]);
    if (vertexFace != face) {
      /* A vertex on the frustum's boundary may classify to the neighbour face: recompute its
       * coordinates on this face from the face's own major axis. */
      float dx, dy, dz;
      aofFaceDirection(face, 0.0f, 0.0f, &dx, &dy, &dz);
      float ma = px[k] * dx + py[k] * dy + pz[k] * dz;
      if (!(ma > 0.0f)) return;
      float ux, uy, uz, vx, vy, vz;
      aofFaceDirection(face, 1.0f, 0.0f, &ux, &uy, &uz);
      aofFaceDirection(face, 0.0f, 1.0f, &vx, &vy, &vz);
      pu[k] = (px[k] * (ux - dx) + py[k] * (uy - dy) + pz[k] * (uz - dz)) / ma;
      pv[k] = (px[k] * (vx - dx) + py[k] * (vy - dy) + pz[k] * (vz - dz)) / ma;
    }
  }
  aofRasterisePolygon(mask, face, pu, pv, count, size);
}

/* Clips the polygon against the plane dot(n, p) >= 0 (n = sign * e_axis + e_major, through
 * the origin). Intersections are computed from the lexicographically smaller endpoint. */
static int aofClipPolygon(float* px, float* py, float* pz, int count, int major, float majorSign,
                          int axis, float axisSign) {
  float qx[AOF_MAX_POLYGON], qy[AOF_MAX_POLYGON], qz[AOF_MAX_POLYGON];
  int out = 0;
  for (int k = 0; k < count; ++k) {
    int next = k + 1 == count ? 0 : k + 1;
    float a[3] = {px[k], py[k], pz[k]};
    float b[3] = {px[next], py[next], pz[next]};
    float da = majorSign * a[major] + axisSign * a[axis];
    float db = majorSign * b[major] + axisSign * b[axis];
    if (da >= 0.0f && out < AOF_MAX_POLYGON) {
      qx[out] = a[0]; qy[out] = a[1]; qz[out] = a[2]; ++out;
    }
    if ((da >= 0.0f) != (db >= 0.0f) && out < AOF_MAX_POLYGON) {
      bool aFirst = a[0] < b[0] || (a[0] == b[0] && (a[1] < b[1] || (a[1] == b[1] && a[2] < b[2])));
      float t = aFirst ? da / (da - db) : db / (db - da);
      const float* from = aFirst ? a : b;
      const float* to = aFirst ? b : a;
      qx[out] = from[0] + t * (to[0] - from[0]);
      qy[out] = from[1] + t * (to[1] - from[1]);
      qz[out] = from[2] + t * (to[2] - from[2]);
      ++out;
    }
  }
  for (int k = 0; k < out; ++k) { px[k] = qx[k]; py[k] = qy[k]; pz[k] = qz[k]; }
  return out;
}

/* Rasterises triangle (a, b, c), given relative to the cube's centre, into all six faces. */
static void aofRasteriseTriangle(uint* mask, float3 a, float3 b, float3 c, uint size) {
  uint faceA, faceB, faceC;
  float pu[3], pv[3];
  aofFaceCoords(a.x, a.y, a.z, &faceA, &pu[0], &pv[0]);
  aofFaceCoords(b.x, b.y, b.z, &faceB, &pu[1], &pv[1]);
  aofFaceCoords(c.x, c.y, c.z, &faceC, &pu[2], &pv[2]);
  if (faceA == faceB && faceA == faceC) {
    /* Common case: the face's frustum is convex, so the whole triangle is inside it. */
    aofRasterisePolygon(mask, faceA, pu, pv, 3, size);
    return;
  }
  for (uint face = 0u; face < 6u; ++face) {
    float px[AOF_MAX_POLYGON] = {a.x, b.x, c.x}, py[AOF_MAX_POLYGON] = {a.y, b.y, c.y},
          pz[AOF_MAX_POLYGON] = {a.z, b.z, c.z};
    int major = (int)(face >> 1);
    float majorSign = (face & 1u) ? -1.0f : 1.0f;
    int count = 3;
    for (int other = 1; other <= 2 && count >= 3; ++other) {
      int axis = (major + other) % 3;
      count = aofClipPolygon(px, py, pz, count, major, majorSign, axis, 1.0f);
      if (count >= 3) count = aofClipPolygon(px, py, pz, count, major, majorSign, axis, -1.0f);
    }
    if (count >= 3) aofProjectAndRasterise(mask, face, px, py, pz, count, size);
  }
}

/* True when the triangle bounded by the sphere (q relative to the cube's centre, radius
 * rho) covers no texel centre: its cap of directions projects inside one face and the
 * square that bounds the projection holds no texel centre. Conservative: false when unsure.
 * The gnomonic projection stretches arc length by at most 1 / cos^2 of the angle to the
 * face axis, so the cap (angular radius theta around q, axis angle phi) projects within
 * theta / cos^2(phi + theta) of q's projection. This is the hot path of the bake: no
 * sqrt, floor or ceil, one reciprocal square root and two divisions. */
static inline bool aofSphereMissesTexelCentres(float3 q, float rho, uint size) {
  float distance2 = dot(q, q);
  if (!(distance2 > 400.0f * rho * rho)) return false; /* theta >= 0.05: not a small cap */
  float3 aq = fabs(q);
  float major = fmax(aq.x, fmax(aq.y, aq.z));
  float invDistance = rsqrt(distance2);
  float theta = 1.001f * rho * invDistance; /* >= asin(rho / |q|) for theta < 0.05 */
  /* cos(phi + theta) >= cos(phi) (1 - theta^2 / 2) - theta, using sin(phi) <= 1 */
  float cosBound = major * invDistance * (1.0f - 0.5f * theta * theta) - theta;
  if (!(cosBound > 0.3f)) return false;
  uint face;
  float u, v;
  aofFaceCoords(q.x, q.y, q.z, &face, &u, &v);
  /* An absolute margin covers the rounding of u and v, as computed here and per vertex. */
  float reach = theta / (cosBound * cosBound) + 1.0e-6f;
  if (!(fabs(u) + reach < 1.0f && fabs(v) + reach < 1.0f)) return false;
  /* In texel units (centres at integers) the square is [x - R, x + R]: it holds no centre
   * when the nearest integer is farther than R. x + 1 > 0, so truncation is floor. */
  float halfSize = 0.5f * (float)size;
  float reachTexels = reach * halfSize;
  float x = (u + 1.0f) * halfSize - 0.5f, y = (v + 1.0f) * halfSize - 0.5f;
  float fx = x + 1.0f - (float)(int)(x + 1.0f), fy = y + 1.0f - (float)(int)(y + 1.0f);
  return fmin(fx, 1.0f - fx) > reachTexels || fmin(fy, 1.0f - fy) > reachTexels;
}

/* cullOneFacing: the occluder is a closed oriented surface and the points lie outside its
 * convex hull, so triangles of one facing cover everything (isClosedOrientedSurface). */
__kernel void aofRenderCoverage(__global const AofTriangle* triangles, uint triangleCount,
                                uint cullOneFacing, __global const AofSamplePoint* points,
                                uint pointCount, __global const AofRowPrefix* rowPrefix,
                                uint cubeSize, __global AofCoverage* coverage) {
  uint id = (uint)get_global_id(0);
  if (id >= pointCount) return;
  uint mask[AOF_MAX_COVERAGE_WORDS];
  uint words = AOF_COVERAGE_WORDS(cubeSize);
  for (uint k = 0u; k < words; ++k) mask[k] = 0u;
  float3 p = (float3)(points[id].x, points[id].y, points[id].z);
  /* Blocks of 32 triangles: a branch-free pass flags the ones that may cover a texel
   * centre (a loop the compiler can vectorise), then only those are rasterised. */
  for (uint base = 0u; base < triangleCount; base += 32u) {
    uint count = min(32u, triangleCount - base);
    uint candidates = 0u;
    for (uint k = 0u; k < count; ++k) {
      __global const AofTriangle* tri = triangles + base + k;
      float3 a = (float3)(tri->v0x, tri->v0y, tri->v0z) - p;
      float3 b = (float3)(tri->v1x, tri->v1y, tri->v1z) - p;
      float3 c = (float3)(tri->v2x, tri->v2y, tri->v2z) - p;
      bool culled = cullOneFacing != 0u && dot(a, cross(b, c)) <= 0.0f;
      float3 centre = (float3)(tri->centreX, tri->centreY, tri->centreZ) - p;
      bool missed = aofSphereMissesTexelCentres(centre, tri->radius, cubeSize);
      candidates |= (culled || missed) ? 0u : (1u << k);
    }
    while (candidates != 0u) {
      uint k = 31u - clz(candidates & (0u - candidates));
      candidates &= candidates - 1u;
      __global const AofTriangle* tri = triangles + base + k;
      float3 a = (float3)(tri->v0x, tri->v0y, tri->v0z) - p;
      float3 b = (float3)(tri->v1x, tri->v1y, tri->v1z) - p;
      float3 c = (float3)(tri->v2x, tri->v2y, tri->v2z) - p;
      aofRasteriseTriangle(mask, a, b, c, cubeSize);
    }
  }
  /* Reduce span by span, in row order: deterministic for a given device. */
  float Omega = 0.0f, ux = 0.0f, uy = 0.0f, uz = 0.0f;
  uint wordsPerRow = AOF_COVERAGE_WORDS_PER_ROW(cubeSize);
  for (uint k = 0u; k < words; ++k) {
    uint bits = mask[k];
    uint row = k / wordsPerRow, column0 = 32u * (k - row * wordsPerRow);
    __global const AofRowPrefix* prefix = rowPrefix + row * (cubeSize + 1u) + column0;
    while (bits != 0u) {
      uint first = 31u - clz(bits & (0u - bits));
      uint above = ~bits & (0xffffffffu << first); /* clear bits at or above the span's start */
      uint end = above == 0u ? 32u : 31u - clz(above & (0u - above));
      bits = end == 32u ? 0u : bits & (0xffffffffu << end);
      AofRowPrefix from = prefix[first], to = prefix[end];
      Omega += to.Omega - from.Omega;
      ux += to.upsilonX - from.upsilonX;
      uy += to.upsilonY - from.upsilonY;
      uz += to.upsilonZ - from.upsilonZ;
    }
  }
  AofCoverage result;
  result.Omega = Omega;
  result.upsilonX = ux;
  result.upsilonY = uy;
  result.upsilonZ = uz;
  coverage[id] = result;
}
