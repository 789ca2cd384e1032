// shaders/optics.glsl (float, on the Vulkan device) against
// renderer/optics/optics.cpp (double): the segment integral and Psi agree on
// a grid of segment parameters spanning thin to opaque pieces, rising,
// falling and constant extinction, for every optical model and glow the PT
// renderer draws, plus Wilhelms-Van Gelder pieces at the GLSL regime boundaries;
// the ray marcher's homogeneous steps and its exact per-cell integral
// (shaders/trilinear_cell.glsl, through shaders/trilinear_probe.comp) against
// optics/trilinear_cell.h; the illumination model (shaders/shading.glsl,
// through shaders/shading_probe.comp) against optics/shading.h on random
// normals, positions, views and lights.
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <span>

#include <gtest/gtest.h>

#include "optics/optics.h"
#include "optics/shading.h"
#include "optics/trilinear_cell.h"
#include "transfer/transfer_function.h"
#include "pt_test_scenes.h"
#include "spirv.h"
#include "vk/context.h"
#include "vk/lighting_texels.h"
#include "vk/raymarch/raymarch_renderer.h"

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

// Runs a probe shader once per input element: binding 0 the inputs, 1 the
// outputs (outPer vec4 per input), 2 (where given) a uniform texel buffer of
// vec4; push constants: the count, then `extra`.
template <class In>
std::vector<glm::vec4> runShader(const gpu::Context& ctx, std::span<const uint32_t> spirv, const std::vector<In>& in,
                                 size_t outPer, const std::vector<glm::vec4>& texels = {}, int32_t extra = 0) {
  const vk::raii::Device& dev = ctx.device();
  gpu::Buffer inBuf(ctx, sizeof(In) * in.size(), vk::BufferUsageFlagBits::eStorageBuffer, true);
  std::memcpy(inBuf.mapped, in.data(), sizeof(In) * in.size());
  gpu::Buffer outBuf(ctx, outPer * sizeof(glm::vec4) * in.size(), vk::BufferUsageFlagBits::eStorageBuffer, true);
  gpu::Buffer texelBuf(ctx, sizeof(glm::vec4) * std::max<size_t>(texels.size(), 1), vk::BufferUsageFlagBits::eUniformTexelBuffer, true);
  if (!texels.empty()) std::memcpy(texelBuf.mapped, texels.data(), sizeof(glm::vec4) * texels.size());
  const bool withTexels = !texels.empty();

  std::vector<vk::DescriptorSetLayoutBinding> bindings = {
      {0, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute},
      {1, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute}};
  if (withTexels) bindings.emplace_back(2, vk::DescriptorType::eUniformTexelBuffer, 1, vk::ShaderStageFlagBits::eCompute);
  vk::raii::DescriptorSetLayout setLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  const vk::DescriptorPoolSize poolSizes[2] = {{vk::DescriptorType::eStorageBuffer, 2}, {vk::DescriptorType::eUniformTexelBuffer, 1}};
  vk::raii::DescriptorPool pool(dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSizes));
  vk::raii::DescriptorSets sets(dev, vk::DescriptorSetAllocateInfo(*pool, *setLayout));
  vk::DescriptorBufferInfo i0(*inBuf.buffer, 0, VK_WHOLE_SIZE), i1(*outBuf.buffer, 0, VK_WHOLE_SIZE);
  const vk::raii::BufferView texelView(dev, vk::BufferViewCreateInfo({}, *texelBuf.buffer, vk::Format::eR32G32B32A32Sfloat, 0, VK_WHOLE_SIZE));
  const vk::BufferView texelHandle = *texelView;
  std::vector<vk::WriteDescriptorSet> writes = {
      vk::WriteDescriptorSet(*sets[0], 0, 0, vk::DescriptorType::eStorageBuffer, nullptr, i0),
      vk::WriteDescriptorSet(*sets[0], 1, 0, vk::DescriptorType::eStorageBuffer, nullptr, i1)};
  if (withTexels) writes.emplace_back(*sets[0], 2, 0, 1, vk::DescriptorType::eUniformTexelBuffer, nullptr, nullptr, &texelHandle);
  dev.updateDescriptorSets(writes, {});
  vk::PushConstantRange range(vk::ShaderStageFlagBits::eCompute, 0, 8);
  vk::raii::PipelineLayout layout(dev, vk::PipelineLayoutCreateInfo({}, *setLayout, range));
  vk::raii::ShaderModule module = gpu::shaderModule(ctx, spirv);
  vk::raii::Pipeline pipeline(dev, nullptr,
                              vk::ComputePipelineCreateInfo({}, {{}, vk::ShaderStageFlagBits::eCompute, *module, "main"}, *layout));
  const uint32_t n = uint32_t(in.size());
  const std::array<int32_t, 2> counts = {int32_t(n), extra};
  ctx.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
    cb.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline);
    cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout, 0, {*sets[0]}, {});
    cb.pushConstants<std::array<int32_t, 2>>(*layout, vk::ShaderStageFlagBits::eCompute, 0, counts);
    cb.dispatch((n + 63) / 64, 1, 1);
    vk::MemoryBarrier toHost(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
  });
  const auto* out = outBuf.data<glm::vec4>();
  return std::vector<glm::vec4>(out, out + outPer * n);
}

// Runs optics_probe.comp over the cases: per case (emitted, transmittance) and psi.
std::vector<glm::vec4> runProbe(const gpu::Context& ctx, const std::vector<Case>& cases) {
  std::vector<Probe> in;
  for (const Case& c : cases)
    in.push_back({glm::vec4(float(c.piece.length), float(c.piece.tauFront), float(c.piece.tauBack), float(int(c.model))),
                  glm::vec4(glm::vec3(c.piece.colorFront), float(int(c.glow))), glm::vec4(glm::vec3(c.piece.colorBack), 0)});
  return runShader(ctx, spirv::koptics_probe_comp, in, 2);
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

// trilinear_probe.comp's Probe: one cell segment and one homogeneous piece.
struct CellProbe {
  glm::vec4 corners0, corners1, entry, exit, glow, color;
};

// The ray marcher's homogeneous steps (optics.glsl homogeneousPiece) are
// integratePiece with equal ends.
TEST(OpticsGlsl, HomogeneousPieceIsIntegratePieceWithEqualEnds) {
  VKVR_REQUIRE_VULKAN();
  std::vector<CellProbe> in;
  std::vector<std::tuple<RayPiece, OpticalModel, Glow>> cases;
  for (int m = 0; m < 5; ++m) {
    const OpticalModel model = m < 2 ? OpticalModel::AbsorptionEmission : m < 4 ? OpticalModel::EmissionOnly : OpticalModel::AbsorptionOnly;
    const Glow glow = m % 2 ? Glow::WilhelmsVanGelder : Glow::WilliamsMax;
    for (double L : {1e-3, 0.05, 0.5, 1.0, 4.0})
      for (double tau : {0.0, 0.01, 0.2, 0.99, 1.01, 3.0, 12.0, 60.0}) {
        RayPiece p;
        p.length = L;
        p.tauFront = p.tauBack = tau;
        p.colorFront = p.colorBack = {0.9, 0.4, 0.05};
        cases.emplace_back(p, model, glow);
        CellProbe probe{};
        probe.exit.w = float(int(model));
        probe.glow = glm::vec4(float(int(glow)), float(L), float(tau), 0);
        probe.color = glm::vec4(glm::vec3(p.colorFront), 0);
        probe.entry.w = 0;  // an empty cell segment
        in.push_back(probe);
      }
  }
  const std::vector<glm::vec4> tf = {glm::vec4(0, 0, 0, 0), glm::vec4(0, 0, 0, 0)};  // one point, s = 0
  const auto gpu = runShader(test::renderer()->context(), spirv::ktrilinear_probe_comp, in, 2, tf, 1);
  double worst = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& [piece, model, glow] = cases[i];
    const PieceLight ref = integratePiece(piece, model, glow);
    for (int k = 0; k < 3; ++k) {
      const double rel = std::fabs(gpu[2 * i + 1][k] - ref.emitted[k]) / std::max(1e-30, std::fabs(ref.emitted[k]));
      const double err = std::fabs(gpu[2 * i + 1][k] - ref.emitted[k]) / (1 + std::fabs(ref.emitted[k]));
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-6) << "case " << i;
      if (ref.emitted[k] > 0) {
        EXPECT_LE(rel, 2e-6) << "case " << i << " L=" << piece.length << " tau=" << piece.tauFront;
      }
    }
    EXPECT_NEAR(gpu[2 * i + 1].w, ref.transmittance, 1e-6) << "case " << i;
  }
  std::printf("homogeneousPiece vs integratePiece over %zu pieces: worst %.3g (relative to 1+|E|)\n", cases.size(), worst);
}

// The ray marcher's exact per-cell integral (trilinear_cell.glsl, float)
// against its C++ twin (optics/trilinear_cell.h integrateTrilinearSegment,
// double, itself within 1e-12 of the defining integral) on random cells and
// segments: ends on two faces or inside (the near and far planes), corners
// that put several table points in a cell (kinks and a discontinuity), every
// optical model and glow.
TEST(OpticsGlsl, TrilinearCellAgreesWithTheCppCellIntegral) {
  VKVR_REQUIRE_VULKAN();
  TransferFunctionSpec spec;
  const auto point = [](double s, glm::dvec3 c, double tau) { return TransferPoint{s, c, tau}; };
  spec.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5), point(0.55, {0.2, 0.9, 0.3}, 0.4),
                 point(0.55, {1.0, 1.0, 0.2}, 1.2), point(0.8, {0.5, 0.1, 0.6}, 3.0)};
  const TransferFunction tf(spec);
  const std::vector<glm::vec4> texels = raymarch::transferTexels(spec);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::pair<OpticalModel, Glow> models[] = {{OpticalModel::AbsorptionEmission, Glow::WilliamsMax},
                                                  {OpticalModel::AbsorptionEmission, Glow::WilhelmsVanGelder},
                                                  {OpticalModel::EmissionOnly, Glow::WilliamsMax},
                                                  {OpticalModel::EmissionOnly, Glow::WilhelmsVanGelder},
                                                  {OpticalModel::AbsorptionOnly, Glow::WilliamsMax}};
  std::vector<std::tuple<TrilinearSegment, OpticalModel, Glow>> cells;
  std::vector<CellProbe> in;
  for (int i = 0; i < 1000; ++i) {
    TrilinearSegment seg;
    // Mostly values around the table's points; a tenth far above its last.
    for (double& x : seg.corner) x = i % 10 == 9 ? 0.5 + 2.0 * unit(rng) : 0.1 + 0.8 * unit(rng);
    const auto onFace = [&](int face) {
      glm::dvec3 p(unit(rng), unit(rng), unit(rng));
      p[face / 2] = face % 2;
      return p;
    };
    const int f0 = int(unit(rng) * 6), f1 = (f0 + 1 + int(unit(rng) * 5)) % 6;
    seg.entry = i % 7 == 0 ? glm::dvec3(unit(rng), unit(rng), unit(rng)) : onFace(f0);
    seg.exit = i % 11 == 0 ? glm::dvec3(unit(rng), unit(rng), unit(rng)) : onFace(f1);
    seg.length = 0.02 + 3.0 * unit(rng);
    const auto [model, glow] = models[i % 5];
    cells.emplace_back(seg, model, glow);
    CellProbe p{};
    p.corners0 = glm::vec4(seg.corner[0], seg.corner[1], seg.corner[2], seg.corner[3]);
    p.corners1 = glm::vec4(seg.corner[4], seg.corner[5], seg.corner[6], seg.corner[7]);
    p.entry = glm::vec4(glm::vec3(seg.entry), float(seg.length));
    p.exit = glm::vec4(glm::vec3(seg.exit), float(int(model)));
    p.glow = glm::vec4(float(int(glow)), 0, 0, 0);
    in.push_back(p);
  }
  const auto gpu = runShader(test::renderer()->context(), spirv::ktrilinear_probe_comp, in, 2, texels, int32_t(spec.points.size()));
  double worst = 0;
  std::vector<double> cuts;
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto& [seg, model, glow] = cells[i];
    // The probe takes the corners and ends in float; so does the reference.
    TrilinearSegment asFloat = seg;
    for (double& x : asFloat.corner) x = float(x);
    asFloat.entry = glm::dvec3(glm::vec3(seg.entry));
    asFloat.exit = glm::dvec3(glm::vec3(seg.exit));
    asFloat.length = float(seg.length);
    const PieceLight ref = integrateTrilinearSegment(asFloat, tf, model, glow, cuts);
    for (int k = 0; k < 3; ++k) {
      const double err = std::fabs(gpu[2 * i][k] - ref.emitted[k]) / (1 + std::fabs(ref.emitted[k]));
      worst = std::max(worst, err);
      EXPECT_LE(err, 5e-6) << "cell " << i << " model " << int(model) << " glow " << int(glow) << ": " << gpu[2 * i][k]
                           << " vs " << ref.emitted[k];
    }
    worst = std::max(worst, double(std::fabs(gpu[2 * i].w - ref.transmittance)));
    EXPECT_NEAR(gpu[2 * i].w, ref.transmittance, 5e-6) << "cell " << i;
  }
  std::printf("trilinear_cell.glsl vs integrateTrilinearSegment over %zu cells: worst %.3g (relative to 1+|E|)\n",
              cells.size(), worst);
}

// shading.glsl's lightFactors and shadedColor against shading.cpp's on
// random unit normals, positions and views (the same float inputs in both),
// for every model, one- and two-sided, with directional lights, a headlight
// and a point light (vk/lighting_texels.h packs the table). The
// few inputs within 1e-4 of a discontinuity of the model (the two-sided
// turn n.V = 0, and n.L = 0, where the specular term jumps) are left out:
// there float and double may rightly take different sides.
TEST(OpticsGlsl, LightingAgreesWithTheCppIlluminationModel) {
  VKVR_REQUIRE_VULKAN();
  std::mt19937 rng(20);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.1f, 1.0f);
  const auto unit = [&] {
    glm::vec3 v;
    do v = glm::vec3(u(rng), u(rng), u(rng));
    while (glm::length(v) < 0.2f);
    return glm::normalize(v);
  };
  struct ShadingProbe {
    glm::vec4 normal, position, toEye, color;
  };
  size_t compared = 0;
  for (const char* model : {"lambert", "phong", "blinn_phong"})
    for (bool twoSided : {true, false}) {
      SCOPED_TRACE(std::string(model) + (twoSided ? " two-sided" : " one-sided"));
      LightingSpec spec;
      spec.model = model;
      spec.ambient = {0.2, 0.3, 0.4};
      spec.material = {0.5, 0.7, std::string(model) == "lambert" ? 0.0 : 0.6, 7.5};
      spec.two_sided = twoSided;
      spec.lights = {{"directional", glm::dvec3(unit()), {1.0, 0.9, 0.8}},
                     {"directional", glm::dvec3(unit()), {0.3, 0.5, 0.2}},
                     {"headlight", {}, {0.6, 0.6, 0.6}},
                     {"point", {0.4, -0.3, 2.0}, {0.7, 0.2, 0.9}}};
      const glm::dvec3 towardEye = glm::dvec3(unit());
      const Illumination il = illuminationOf(spec, towardEye);
      std::vector<ShadingProbe> in;
      for (int k = 0; k < 400; ++k)
        in.push_back({glm::vec4(unit(), float(k % 2)), glm::vec4(u(rng), u(rng), u(rng), 3.0f * pos(rng)),
                      glm::vec4(unit(), 0.0f), glm::vec4(pos(rng), pos(rng), pos(rng), 0.0f)});
      const auto gpu = runShader(test::renderer()->context(), spirv::kshading_probe_comp, in, 3,
                                 gpu::lightingTexels(il, glm::dvec3(0.0)));
      for (size_t k = 0; k < in.size(); ++k) {
        const ShadingProbe& p = in[k];
        const glm::dvec3 n(p.normal), x(p.position), v(p.toEye);
        const glm::dvec3 nv = twoSided && glm::dot(n, v) < 0 ? -n : n;
        bool nearJump = twoSided && std::abs(glm::dot(n, v)) < 1e-4;
        for (const ShadingLight& l : il.lights)
          nearJump |= std::abs(glm::dot(nv, l.point ? glm::normalize(l.vector - x) : l.vector)) < 1e-4;
        if (nearJump) continue;
        const LightFactors f = lightFactors(il, n, x, v);
        const Glow glow = p.normal.w == 0.0f ? Glow::WilliamsMax : Glow::WilhelmsVanGelder;
        const glm::dvec3 shaded = shadedColor(glm::dvec3(p.color), p.position.w, f, glow);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(gpu[3 * k][c], f.diffuse[c], 2e-6 * (1 + f.diffuse[c])) << "D, probe " << k;
          EXPECT_NEAR(gpu[3 * k + 1][c], f.specular[c], 1e-5 * (1 + f.specular[c])) << "S, probe " << k;
          EXPECT_NEAR(gpu[3 * k + 2][c], shaded[c], 1e-5 * (1 + shaded[c])) << "shaded colour, probe " << k;
        }
        ++compared;
      }
    }
  EXPECT_GT(compared, 2300u);  // of 2400: the discontinuities take few
}

}  // namespace
}  // namespace vkvr
