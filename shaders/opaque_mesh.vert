#version 450
// The opaque meshes of a projected-tetrahedra frame (vk/pt/object_pass.cpp),
// drawn before the tets: positions come projected (clip coordinates made on
// the host in double, with the tets' pixel convention), the rest passes on.
layout(location = 0) in vec4 clipPos;
layout(location = 1) in vec4 eyePos;  // relative to the eye
layout(location = 2) in vec4 normal;  // face normal, or the corner's vertex normal (not unit)
layout(location = 3) in vec4 color;   // rgb, 1 where shaded

layout(location = 0) smooth out vec3 position;
layout(location = 1) smooth out vec3 shadingNormal;
layout(location = 2) flat out vec4 surfaceColor;

void main() {
  gl_Position = clipPos;
  position = eyePos.xyz;
  shadingNormal = normal.xyz;
  surfaceColor = color;
}
