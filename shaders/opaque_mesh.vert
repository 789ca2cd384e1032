#version 450
// The opaque meshes of a frame (vk/object_pass.cpp), drawn before the volume:
// positions come projected (clip coordinates made on the host in double, with
// the tets' pixel convention) and pushed out a little, so that the rasterizer
// covers every sample the triangle does; the fragment decides exactly
// (opaque_mesh.frag), reading the triangle's corners from the triangle table.
layout(location = 0) in vec4 clipPos;

layout(location = 0) flat out uint triangle;

void main() {
  gl_Position = clipPos;
  triangle = uint(gl_VertexIndex) / 3u;  // non-indexed: three corners per triangle
}
