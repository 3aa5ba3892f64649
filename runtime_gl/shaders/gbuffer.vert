// G-buffer pass: world-space position and normal of every visible receiver.
layout(location = 0) in vec3 meshPosition;
layout(location = 1) in vec3 meshNormal;
layout(location = 2) in vec2 meshSelfOcclusion;  // the shading vertex's own A, front and back (self_occlusion.h)

uniform mat4 modelToWorld;
uniform mat3 normalToWorld;
uniform mat4 worldToClip;

out vec3 worldPosition;
out vec3 worldNormal;
out vec2 selfOcclusion;

void main() {
  vec4 world = modelToWorld * vec4(meshPosition, 1.0);
  worldPosition = world.xyz;
  worldNormal = normalToWorld * meshNormal;
  selfOcclusion = meshSelfOcclusion;
  gl_Position = worldToClip * world;
}
