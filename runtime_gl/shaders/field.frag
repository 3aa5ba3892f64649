// Evaluates METHOD.md's run-time formula (aof_runtime.h, prepended) for the receiver seen
// at this pixel and writes 1 - A; blending multiplies it into the accumulated visibility.
uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform samplerCube abcr0Map;  // a, b, c, r0
uniform samplerCube c0eMap;    // C0, e
uniform samplerCube c1dMap;    // C1, d
uniform samplerCube c2Map;     // C2
uniform sampler2D acapTable;   // Acap over (Omega / 2 pi, (cos beta + 1) / 2)
uniform mat4 worldToField;     // to the field frame, in bounding radii
uniform mat3 normalToField;    // rotation part
uniform float occluderId;      // its object's id in the G-buffer (gbuffer_encoding.h)
uniform float A0;
uniform float insideExponent;  // p
uniform float centreDriftScale;  // the direction model's k (aofCentreDrift; 0 before format version 5)
uniform float omegaNearScale;    // the Omega model's near scale (aofOmegaNearTerm; 0 before format version 6)
uniform float rNear;
uniform float rFar;
uniform vec3 sheetNormal;      // a sheet's plane normal (its cube map is remapped), or 0
// A sheet's region (FieldEvaluator::sheetEdges): boundary edges (ax, ay, bx, by) in the plane
// basis (sheetU, sheetV), field units, the region on their left.
uniform vec4 sheetEdges[AOF_SHEET_MAX_EDGES];
uniform int sheetEdgeCount;
uniform vec3 sheetU;
uniform vec3 sheetV;
uniform float sheetHalfThickness;  // field units; -1: unknown (a file from before regions)
// A layered sheet (FieldLayer; layerCount 0 otherwise): layer l's convex outline is sheetEdges
// [l * 32, l * 32 + layerEdgeCount[l]) in the basis (sheetU, sheetV) of layerNormal.
uniform int layerCount;
uniform vec3 layerNormal;
uniform float layerOffset[4];
uniform float layerHalfThickness[4];
uniform int layerEdgeCount[4];

layout(location = 0) out vec4 visibility;

float aofAcapLookup(float Omega, float cb) {
  vec2 size = vec2(textureSize(acapTable, 0));
  vec2 at = vec2(clamp(Omega / AOF_TWO_PI, 0.0, 1.0), clamp(0.5 * (cb + 1.0), 0.0, 1.0));
  // Texel centres hold the exact table points, edges included: sample between them.
  return texture(acapTable, (at * (size - 1.0) + 0.5) / size).r;
}

// regionOcclusion (host/src/field/field_evaluator.cpp) in GLSL: Lambert's formula over the
// region's edges, clipped to n's side of x's tangent plane.
float sheetRegionOcclusion(vec3 x, vec3 n) {
  if (abs(dot(sheetNormal, x)) < AOF_SHEET_PLANE_TOLERANCE) return 0.0;
  vec3 along = cross(sheetNormal, n);
  float alongLength = length(along);
  vec3 e = alongLength > 0.0 ? along / alongLength : vec3(0.0);
  float sum = 0.0;
  for (int k = 0; k < sheetEdgeCount; ++k) {
    vec3 a = sheetEdges[k].x * sheetU + sheetEdges[k].y * sheetV - x;
    vec3 b = sheetEdges[k].z * sheetU + sheetEdges[k].w * sheetV - x;
    sum += aofClippedEdgeOcclusion(a.x, a.y, a.z, b.x, b.y, b.z, n.x, n.y, n.z, e.x, e.y, e.z);
  }
  return min(abs(sum) / AOF_TWO_PI, 1.0);
}

// layeredOcclusion (host/src/field/field_evaluator.cpp) in GLSL: the union of the layers'
// regions, each region's edges where they lie outside every other same-side region.
float layeredOcclusion(vec3 x, vec3 n) {
  vec3 along = cross(layerNormal, n);
  float alongLength = length(along);
  vec3 e = alongLength > 0.0 ? along / alongLength : vec3(0.0);
  float height = dot(x, layerNormal);
  vec2 foot = vec2(dot(x, sheetU), dot(x, sheetV));
  float faceDistance[4];
  for (int l = 0; l < layerCount; ++l) {
    float above = height - layerOffset[l];
    faceDistance[l] = abs(above) < AOF_SHEET_PLANE_TOLERANCE ? 0.0 : aofSheetFaceHeight(above, layerHalfThickness[l]);
  }
  float sumBelow = 0.0, sumAbove = 0.0;
  for (int i = 0; i < layerCount; ++i) {
    if (faceDistance[i] == 0.0) continue;
    for (int k = 0; k < layerEdgeCount[i]; ++k) {
      vec4 edge = sheetEdges[i * 32 + k];
      vec2 a = edge.xy, b = edge.zw;
      float insideFrom[4], insideTo[4];
      int intervals = 0;
      for (int j = 0; j < layerCount; ++j) {
        if (j == i || faceDistance[j] == 0.0 || (faceDistance[j] > 0.0) != (faceDistance[i] > 0.0)) continue;
        float scale = faceDistance[j] / faceDistance[i];
        vec2 pa = foot + (a - foot) * scale, pb = foot + (b - foot) * scale;
        float from = 0.0, to = 1.0;
        for (int c = 0; c < layerEdgeCount[j]; ++c) {
          vec4 clip = sheetEdges[j * 32 + c];
          vec2 corner = clip.xy, d = clip.zw - clip.xy;
          float start = d.x * (pa.y - corner.y) - d.y * (pa.x - corner.x);
          float slope = d.x * (pb.y - pa.y) - d.y * (pb.x - pa.x);
          if (slope == 0.0) {
            if (start < 0.0) {
              from = 1.0;
              to = 0.0;
            }
          } else if (slope > 0.0) {
            from = max(from, -start / slope);
          } else {
            to = min(to, -start / slope);
          }
        }
        if (from < to) {
          insideFrom[intervals] = from;
          insideTo[intervals] = to;
          ++intervals;
        }
      }
      for (int p = 1; p < intervals; ++p) {
        for (int q = p; q > 0 && insideFrom[q] < insideFrom[q - 1]; --q) {
          float f = insideFrom[q];
          insideFrom[q] = insideFrom[q - 1];
          insideFrom[q - 1] = f;
          float t = insideTo[q];
          insideTo[q] = insideTo[q - 1];
          insideTo[q - 1] = t;
        }
      }
      vec3 planeShift = (height - faceDistance[i]) * layerNormal - x;
      vec3 pa = a.x * sheetU + a.y * sheetV + planeShift, pb = b.x * sheetU + b.y * sheetV + planeShift;
      float cursor = 0.0;
      for (int p = 0; p <= intervals; ++p) {
        float to = p < intervals ? insideFrom[p] : 1.0;
        if (to > cursor) {
          vec3 p0 = pa + cursor * (pb - pa), p1 = pa + to * (pb - pa);
          float term = aofClippedEdgeOcclusion(p0.x, p0.y, p0.z, p1.x, p1.y, p1.z, n.x, n.y, n.z, e.x, e.y, e.z);
          if (faceDistance[i] > 0.0) {
            sumAbove += term;
          } else {
            sumBelow += term;
          }
        }
        if (p < intervals) cursor = max(cursor, insideTo[p]);
      }
    }
  }
  return min((abs(sumBelow) + abs(sumAbove)) / AOF_TWO_PI, 1.0);
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 position = texelFetch(gPosition, pixel, 0);
  vec4 normal = texelFetch(gNormal, pixel, 0);
  if (position.w != AOF_GBUFFER_RECEIVER || normal.w == occluderId) {  // nothing, non-receiver, or itself
    visibility = vec4(1.0);
    return;
  }
  vec3 x = (worldToField * vec4(position.xyz, 1.0)).xyz;
  vec3 n = normalize(normalToField * normal.xyz);
  float r = length(x);
  if (!(r < rFar)) {
    visibility = vec4(1.0);
    return;
  }
  if (layerCount > 0) {  // a layered sheet: its regions' union, not the cube map
    visibility = vec4(1.0 - layeredOcclusion(x, n) * aofFade(r, rNear, rFar));
    return;
  }
  vec3 w = r > 0.0 ? x / r : vec3(0.0, 0.0, 1.0);
  vec3 lookup = w;
  if (sheetNormal != vec3(0.0)) {  // a sheet's look-up is remapped
    float s = dot(w, sheetNormal), lookupSine = aofSheetLookupSine(s);
    lookup = aofSheetLookupScale(s, lookupSine) * (w - s * sheetNormal) + lookupSine * sheetNormal;
  }
  vec4 abcr0 = texture(abcr0Map, lookup);
  vec4 C0e = texture(c0eMap, lookup);
  vec4 C1d = texture(c1dMap, lookup);
  vec3 C2 = texture(c2Map, lookup).xyz;
  float regionA = 0.0, regionWeight = 0.0;
  if (sheetEdgeCount > 0) {
    float height = dot(x, sheetNormal);
    regionWeight = aofSheetRegionWeight(r, abcr0.w, height, sheetHalfThickness);
    if (regionWeight > 0.0 && abs(height) >= AOF_SHEET_PLANE_TOLERANCE) {
      regionA = sheetRegionOcclusion(x + (aofSheetFaceHeight(height, sheetHalfThickness) - height) * sheetNormal, n);
    }
  }
  float A = aofFieldOcclusion(abcr0.x, abcr0.y, abcr0.z, abcr0.w, C0e.x, C0e.y, C0e.z, C1d.x, C1d.y, C1d.z, C2.x, C2.y, C2.z,
                              C1d.w, C0e.w, centreDriftScale, omegaNearScale, A0, insideExponent, rNear, rFar, x.x, x.y, x.z, n.x, n.y, n.z, sheetNormal.x,
                              sheetNormal.y, sheetNormal.z, regionA, regionWeight);
  visibility = vec4(1.0 - A);
}
