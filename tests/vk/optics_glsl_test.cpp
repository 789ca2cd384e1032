// shaders/optics.glsl (float, on the Vulkan device) against
// renderer/optics/optics.cpp (double): the segment integral and Psi agree on
// a grid of segment parameters spanning thin to opaque pieces, rising,
// falling and constant extinction, for every optical model and glow the PT
// renderer draws, plus Wilhelms-Van Gelder pieces at the GLSL regime boundaries.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "optics/optics.h"
#include "pt_test_scenes.h"
#include "spirv.h"
#include "vk/context.h"

namespace vkvr {
namespace {

struct Probe {
  glm::vec4 lengthTau, cFront, cBack;
};

struct Case {
  RayPiece piece;
  OpticalModel model;
  Glow glow;
};

// Runs optics_probe.comp over the cases: per case (emitted, transmittance) and psi.
std::vector<glm::vec4> runProbe(const gpu::Context& ctx, const std::vector<Case>& cases) {
  const vk::raii::Device& dev = ctx.device();
  std::vector<Probe> in;
  for (const Case& c : cases)
    in.push_back({glm::vec4(float(c.piece.length), float(c.piece.tauFront), float(c.piece.tauBack), float(int(c.model))),
                  glm::vec4(glm::vec3(c.piece.colorFront), float(int(c.glow))), glm::vec4(glm::vec3(c.piece.colorBack), 0)});
  gpu::Buffer inBuf(ctx, sizeof(Probe) * in.size(), vk::BufferUsageFlagBits::eStorageBuffer, true);
  std::memcpy(inBuf.mapped, in.data(), sizeof(Probe) * in.size());
  gpu::Buffer outBuf(ctx, 2 * sizeof(glm::vec4) * in.size(), vk::BufferUsageFlagBits::eStorageBuffer, true);

  std::vector<vk::DescriptorSetLayoutBinding> bindings = {
      {0, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute},
      {1, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute}};
  vk::raii::DescriptorSetLayout setLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  vk::DescriptorPoolSize poolSize(vk::DescriptorType::eStorageBuffer, 2);
  vk::raii::DescriptorPool pool(dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSize));
  vk::raii::DescriptorSets sets(dev, vk::DescriptorSetAllocateInfo(*pool, *setLayout));
  vk::DescriptorBufferInfo i0(*inBuf.buffer, 0, VK_WHOLE_SIZE), i1(*outBuf.buffer, 0, VK_WHOLE_SIZE);
  dev.updateDescriptorSets({vk::WriteDescriptorSet(*sets[0], 0, 0, vk::DescriptorType::eStorageBuffer, nullptr, i0),
                            vk::WriteDescriptorSet(*sets[0], 1, 0, vk::DescriptorType::eStorageBuffer, nullptr, i1)},
                           {});
  vk::PushConstantRange range(vk::ShaderStageFlagBits::eCompute, 0, 4);
  vk::raii::PipelineLayout layout(dev, vk::PipelineLayoutCreateInfo({}, *setLayout, range));
  vk::raii::ShaderModule module = gpu::shaderModule(ctx, spirv::koptics_probe_comp);
  vk::raii::Pipeline pipeline(dev, nullptr,
                              vk::ComputePipelineCreateInfo({}, {{}, vk::ShaderStageFlagBits::eCompute, *module, "main"}, *layout));
  const uint32_t n = uint32_t(in.size());
  ctx.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
    cb.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline);
    cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout, 0, {*sets[0]}, {});
    cb.pushConstants<uint32_t>(*layout, vk::ShaderStageFlagBits::eCompute, 0, n);
    cb.dispatch((n + 63) / 64, 1, 1);
    vk::MemoryBarrier toHost(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
  });
  const auto* out = outBuf.data<glm::vec4>();
  return std::vector<glm::vec4>(out, out + 2 * n);
}

TEST(OpticsGlsl, SegmentIntegralAndPsiAgreeWithTheCppOptics) {
  VKVR_REQUIRE_VULKAN();
  const double lengths[] = {0.0, 1e-3, 0.05, 0.5, 1.0, 4.0};
  const double taus[] = {0.0, 0.01, 0.2, 0.99, 1.0, 1.01, 3.0, 12.0, 60.0};
  const struct {
    OpticalModel model;
    Glow glow;
  } models[] = {{OpticalModel::AbsorptionEmission, Glow::WilliamsMax},
                {OpticalModel::AbsorptionEmission, Glow::WilhelmsVanGelder},
                {OpticalModel::EmissionOnly, Glow::WilliamsMax},
                {OpticalModel::EmissionOnly, Glow::WilhelmsVanGelder},
                {OpticalModel::AbsorptionOnly, Glow::WilliamsMax}};
  std::vector<Case> cases;
  for (const auto& m : models)
    for (double L : lengths)
      for (double tf : taus)
        for (double tb : taus) {
          Case c;
          c.piece.length = L;
          c.piece.tauFront = tf;
          c.piece.tauBack = tb;
          c.piece.colorFront = {0.9, 0.4, 0.05};
          c.piece.colorBack = {0.1, 0.6, 1.0};
          c.model = m.model;
          c.glow = m.glow;
          cases.push_back(c);
        }
  // Wilhelms-Van Gelder absorption-emission across optics.glsl's regime
  // boundaries: depth 8 (Gauss / thick), back/front extinction ratios around
  // 1 +- 12.5% (series / closed form), depth 33 (the series' recurrences).
  for (double depth : {1.01, 3.0, 7.9, 8.1, 12.0, 20.0, 32.9, 33.1, 60.0, 200.0})
    for (double ratio : {0.3, 0.85, 0.874, 0.876, 0.9, 0.99, 1.0, 1.05, 1.14, 1.143, 1.15, 1.3, 3.0}) {
      Case c;
      c.piece.length = 2.0;
      c.piece.tauFront = depth / 2.0;
      c.piece.tauBack = depth * ratio / 2.0;
      c.piece.colorFront = {0.9, 0.4, 0.05};
      c.piece.colorBack = {0.1, 0.6, 1.0};
      c.model = OpticalModel::AbsorptionEmission;
      c.glow = Glow::WilhelmsVanGelder;
      cases.push_back(c);
      std::swap(c.piece.tauFront, c.piece.tauBack);
      cases.push_back(c);
    }
  const auto gpu = runProbe(test::renderer()->context(), cases);
  double worstLight = 0, worstPsi = 0, worstThin = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const PieceLight ref = integratePiece(c.piece, c.model, c.glow);
    // Float: 1e-6 relative to 1 + the value (emission-only grows with L tau).
    for (int k = 0; k < 3; ++k) {
      const double err = std::fabs(gpu[2 * i][k] - ref.emitted[k]) / (1.0 + std::fabs(ref.emitted[k]));
      worstLight = std::max(worstLight, err);
      ASSERT_LE(err, 1e-6) << "case " << i << " L=" << c.piece.length << " tf=" << c.piece.tauFront
                           << " tb=" << c.piece.tauBack << " model " << int(c.model) << " glow " << int(c.glow)
                           << ": emitted " << gpu[2 * i][k] << " vs " << ref.emitted[k];
    }
    ASSERT_NEAR(gpu[2 * i].w, ref.transmittance, 1e-6) << "case " << i;
    // Thin absorption-emission pieces (optical depth up to 1, where 1 - Psi
    // and 1 - T would cancel if computed as such): relative accuracy.
    const double depth = c.piece.length * std::max(c.piece.tauFront, c.piece.tauBack);
    if (c.model == OpticalModel::AbsorptionEmission && depth > 0 && depth <= 1.0) {
      for (int k = 0; k < 3; ++k) {
        const double rel = std::fabs(gpu[2 * i][k] - ref.emitted[k]) / std::fabs(ref.emitted[k]);
        worstThin = std::max(worstThin, rel);
        ASSERT_LE(rel, 2e-6) << "thin case " << i << " L=" << c.piece.length << " tf=" << c.piece.tauFront
                             << " tb=" << c.piece.tauBack << " glow " << int(c.glow) << ": emitted " << gpu[2 * i][k]
                             << " vs " << ref.emitted[k];
      }
    }
    if (c.model == OpticalModel::AbsorptionEmission) {
      const double p = psi(c.piece.tauBack * c.piece.length, c.piece.tauFront * c.piece.length);
      worstPsi = std::max(worstPsi, std::fabs(gpu[2 * i + 1].x - p));
      ASSERT_NEAR(gpu[2 * i + 1].x, p, 1e-6) << "psi, case " << i << " L=" << c.piece.length << " tf="
                                             << c.piece.tauFront << " tb=" << c.piece.tauBack;
    }
  }
  std::printf("GLSL vs C++ optics over %zu pieces: worst emitted error %.3g (relative to 1+|E|), worst psi error %.3g; "
              "thin absorption-emission pieces: emitted %.3g relative to E\n",
              cases.size(), worstLight, worstPsi, worstThin);
}

}  // namespace
}  // namespace vkvr
