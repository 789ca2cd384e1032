// The lighting table that shaders/shading.glsl reads (its layout is written
// there), shared by the projected-tetrahedra renderer and the ray marcher.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace vkvr {
struct Illumination;  // optics/shading.h
}

namespace vkvr::gpu {

// The illumination with point lights' positions relative to origin (the
// frame the shaders work in: PT's is the eye's).
std::vector<glm::vec4> lightingTexels(const Illumination& illumination, const glm::dvec3& origin);

}  // namespace vkvr::gpu
