// Final image: ambient light times (1 - A), plus an optional directional light. A combines the
// fields' product (visibilityBuffer) with the object's own occlusion (selfBuffer) as the
// paper combines occluders: visibility (1 - A_fields)(1 - A_self).
uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D gAlbedo;
uniform sampler2D visibilityBuffer;
uniform sampler2D selfBuffer;
uniform float selfWeight;  // 1: multiply by 1 - A_self; 0: the visibility buffer is complete
uniform vec3 ambient;
uniform vec3 lightDirection;  // towards the light
uniform vec3 lightColour;
uniform vec3 background;

layout(location = 0) out vec4 colour;

vec3 toSrgb(vec3 linear) {
  linear = clamp(linear, 0.0, 1.0);
  return mix(12.92 * linear, 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, linear));
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 position = texelFetch(gPosition, pixel, 0);
  if (position.w == AOF_GBUFFER_NOTHING) {
    colour = vec4(toSrgb(background), 1.0);
    return;
  }
  vec3 n = texelFetch(gNormal, pixel, 0).xyz;
  vec3 albedo = texelFetch(gAlbedo, pixel, 0).rgb;
  float v = texelFetch(visibilityBuffer, pixel, 0).r * (1.0 - selfWeight * texelFetch(selfBuffer, pixel, 0).r);
  vec3 lit = albedo * (ambient * v + lightColour * max(dot(n, lightDirection), 0.0));
  colour = vec4(toSrgb(lit), 1.0);
}
