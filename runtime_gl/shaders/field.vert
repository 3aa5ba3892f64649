// Field pass: one proxy volume (a box bounding the occluder's r_far sphere) per occluder.
layout(location = 0) in vec3 cubePosition;  // unit cube [-1, 1]^3

uniform mat4 proxyToClip;

void main() { gl_Position = proxyToClip * vec4(cubePosition, 1.0); }
