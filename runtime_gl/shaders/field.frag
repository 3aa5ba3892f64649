// Evaluates METHOD.md's run-time formula (aof_runtime.h, prepended) for the receiver seen
// at this pixel and writes 1 - A; blending multiplies it into the accumulated visibility.
uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform samplerCube abcr0Map;  // a, b, c, r0
uniform samplerCube c0Map;     // C0
uniform samplerCube c1dMap;    // C1, d
uniform sampler2D acapTable;   // Acap over (Omega / 2 pi, (cos beta + 1) / 2)
uniform mat4 worldToField;     // to the field frame, in bounding radii
uniform mat3 normalToField;    // rotation part
uniform float occluderId;      // its object's id in the G-buffer (gbuffer_encoding.h)
uniform float A0;
uniform float insideExponent;  // p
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
  vec3 w = r > 0.0 ? x / r : vec3(0.0, 0.0, 1.0);
  vec3 lookup = w;
  if (sheetNormal != vec3(0.0)) {  // a sheet's look-up is remapped
    float s = dot(w, sheetNormal), lookupSine = aofSheetLookupSine(s);
    lookup = aofSheetLookupScale(s, lookupSine) * (w - s * sheetNormal) + lookupSine * sheetNormal;
  }
  vec4 abcr0 = texture(abcr0Map, lookup);
  vec3 C0 = texture(c0Map, lookup).xyz;
  vec4 C1d = texture(c1dMap, lookup);
  float regionA = 0.0, regionWeight = 0.0;
  if (sheetEdgeCount > 0) {
    float height = dot(x, sheetNormal);
    regionWeight = aofSheetRegionWeight(r, abcr0.w, height, sheetHalfThickness);
    if (regionWeight > 0.0 && abs(height) >= AOF_SHEET_PLANE_TOLERANCE) {
      regionA = sheetRegionOcclusion(x + (aofSheetFaceHeight(height, sheetHalfThickness) - height) * sheetNormal, n);
    }
  }
  float A = aofFieldOcclusion(abcr0.x, abcr0.y, abcr0.z, abcr0.w, C0.x, C0.y, C0.z, C1d.x, C1d.y, C1d.z, C1d.w,
                              A0, insideExponent, rNear, rFar, x.x, x.y, x.z, n.x, n.y, n.z, sheetNormal.x,
                              sheetNormal.y, sheetNormal.z, regionA, regionWeight);
  visibility = vec4(1.0 - A);
}
