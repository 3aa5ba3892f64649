in vec3 worldPosition;
in vec3 worldNormal;
in vec2 selfOcclusion;

uniform float receiverId;     // whose surface (gbuffer_encoding.h)
uniform float receivesFlag;   // AOF_GBUFFER_RECEIVER or AOF_GBUFFER_NON_RECEIVER
uniform vec3 albedo;

layout(location = 0) out vec4 gPosition;  // w: what it shows (gbuffer_encoding.h)
layout(location = 1) out vec4 gNormal;    // w: receiver id
layout(location = 2) out vec4 gAlbedo;
layout(location = 3) out float gSelf;     // own A, interpolated; 0 on what receives nothing

void main() {
  vec3 n = normalize(worldNormal);
  if (!gl_FrontFacing) n = -n;  // open meshes: the side seen is the side lit
  gPosition = vec4(worldPosition, receivesFlag);
  gNormal = vec4(n, receiverId);
  gAlbedo = vec4(albedo, 1.0);
  gSelf = receivesFlag == AOF_GBUFFER_RECEIVER ? clamp(gl_FrontFacing ? selfOcclusion.x : selfOcclusion.y, 0.0, 1.0) : 0.0;
}
