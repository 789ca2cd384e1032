// Triangle meshes: the opaque surfaces a spec embeds in the volume
// (objects[].type "opaque_mesh"), read from OFF, PLY, OBJ or STL files, and
// the marching-tetrahedra triangulation of an isosurface (the projected-
// tetrahedra renderer's approximation of it).
//
// Readers triangulate polygons as fans from their first corner and merge
// vertices of exactly equal position (STL repeats every vertex per facet):
// the exact integrator's ray-triangle test is watertight only where
// neighbouring triangles share their vertices. Each throws InputError naming
// the file and the line (text) or byte (binary) for bad input (truncation,
// wrong counts, indices out of range, non-finite coordinates, polygons with
// fewer than three corners, a file without triangles).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vkvr {

struct TriangleMesh {
  std::vector<glm::dvec3> points;
  std::vector<std::array<int32_t, 3>> triangles;  // counter-clockwise seen from outside (right-hand rule)
  // The file's normals at each triangle's corners (OFF's NOFF, PLY's nx ny
  // nz, OBJ's vn), or empty where the file gives none for some corner; then
  // normalsMissing says where.
  std::vector<std::array<glm::dvec3, 3>> cornerNormals;
  std::string normalsMissing;
};

// Geomview OFF ("OFF" or "NOFF" header, optional; vertex and face counts,
// then x y z [nx ny nz] per vertex and "n i_1 ... i_n" per face, 0-based).
TriangleMesh readOffSurface(const std::filesystem::path& file);
// PLY 1.0, ascii or binary (either byte order): element vertex with
// properties x y z [nx ny nz] of any scalar type, element face with a list
// property vertex_indices (or vertex_index); other elements and properties
// are read past.
TriangleMesh readPly(const std::filesystem::path& file);
// Wavefront OBJ: v, vn, f (v, v/vt, v/vt/vn, v//vn; negative indices count
// back); other statements (vt, o, g, s, usemtl, mtllib, l, p) read past.
TriangleMesh readObj(const std::filesystem::path& file);
// STL, binary (84-byte header and count, 50 bytes per facet: the size says
// so) or ascii (solid / facet normal / outer loop / vertex x3 / endloop /
// endfacet / endsolid). Facet normals are not vertex normals: none are kept.
TriangleMesh readStl(const std::filesystem::path& file);

// Dispatches on format ("off", "ply", "obj", "stl").
TriangleMesh readSurface(const std::filesystem::path& file, const std::string& format);

// world = m * p for the points; normals by the inverse transpose (and
// renormalised); a transform of negative determinant keeps the triangles'
// winding outward by reversing it.
void transformSurface(TriangleMesh& mesh, const glm::dmat4& m);

// The geometric normal of triangle t, (b - a) x (c - a), not normalised.
glm::dvec3 faceNormal(const TriangleMesh& mesh, size_t t);

}  // namespace vkvr
