in vec3 worldPosition;
in vec3 worldNormal;
in vec2 selfOcclusion;

uniform float receiverId;     // object index + 2; the ground is 1
uniform float receivesFlag;   // 1: receives occlusion, 0.5: does not
uniform vec3 albedo;

layout(location = 0) out vec4 gPosition;  // w: 0 nothing, 1 receiver, 0.5 non-receiver
layout(location = 1) out vec4 gNormal;    // w: receiver id
layout(location = 2) out vec4 gAlbedo;
layout(location = 3) out float gSelf;     // own A, interpolated; 0 on what receives nothing

void main() {
  vec3 n = normalize(worldNormal);
  if (!gl_FrontFacing) n = -n;  // open meshes: the side seen is the side lit
  gPosition = vec4(worldPosition, receivesFlag);
  gNormal = vec4(n, receiverId);
  gAlbedo = vec4(albedo, 1.0);
  gSelf = receivesFlag == 1.0 ? clamp(gl_FrontFacing ? selfOcclusion.x : selfOcclusion.y, 0.0, 1.0) : 0.0;
}
