#include "vk/lighting_texels.h"

#include "optics/shading.h"

namespace vkvr::gpu {

std::vector<glm::vec4> lightingTexels(const Illumination& il, const glm::dvec3& origin) {
  const float model = il.model == IlluminationModel::Phong ? 1.0f : il.model == IlluminationModel::BlinnPhong ? 2.0f : 0.0f;
  std::vector<glm::vec4> t = {glm::vec4(glm::vec3(il.ka * il.ambient), model),
                              glm::vec4(float(il.kd), float(il.ks), float(il.power), il.twoSided ? 1.0f : 0.0f),
                              glm::vec4(float(il.lights.size()), 0.0f, 0.0f, 0.0f)};
  for (const ShadingLight& l : il.lights) {
    t.push_back(glm::vec4(glm::vec3(l.point ? l.vector - origin : l.vector), l.point ? 1.0f : 0.0f));
    t.push_back(glm::vec4(glm::vec3(l.color), 0.0f));
  }
  return t;
}

}  // namespace vkvr::gpu
