#include "vk/raymarch/approximations.h"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace vkvr::raymarch {

const std::vector<gpu::ApproximationKey>& approximationKeys() {
  static const std::vector<gpu::ApproximationKey> keys = {
      {"step", "cells|D",
       "cells: walk the lattice, each cell's cubic integrated in closed form (exact); D: fixed steps of D world "
       "units, or of D times the smallest cell edge with the suffix vox (e.g. 0.5vox)"},
      {"origin", "entry|view_planes",
       "first sample one step past the volume's entry point (VTK), or on planes parallel to the view plane at "
       "multiples of the step (slice-based)"},
      {"jitter", "none|white|blue", "a per-pixel offset of the first sample, a fraction of a step, from a tiled pattern"},
      {"jitter_tile", "N", "the jitter pattern's tile, N x N pixels (2..128; VTK: 64)"},
      {"integration", "riemann|trapezoid|preint:N",
       "a step's colour and opacity from its sample, averaged from its two ends, or looked up in an NxN "
       "pre-integration table over (front, back) scalar for the step (N<=1024)"},
      {"opacity", "exp|linear", "opacity of a unit step: 1-exp(-tau u), or tau u clamped to 1 (u = 1/max tau)"},
      {"correction", "on|off", "opacity corrected for the step, 1-(1-alpha)^(step/u), or left as for a unit step"},
      {"tf_table", "exact|N", "the transfer function exactly, or baked into N entries with linear lookup (VTK: 1024)"},
      {"filter", "trilinear|hardware|nearest",
       "trilinear interpolation in float, the sampler's linear filter (subTexelPrecisionBits weights), or the "
       "nearest sample"},
      {"volume", "r32f|r16|r8", "storage of the 3-D image: float, or 16/8-bit normalised over the data range"},
      {"early_termination", "off|A", "stop a ray once its accumulated opacity exceeds A (VTK: 1-1/255)"},
      {"gradient", "analytic|central|sobel",
       "lit specs: the normal from the trilinear interpolant's own gradient at the sample (exact), from central "
       "differences of the interpolant one voxel either side of the sample (VTK's GPU mapper), or from the 3x3x3 "
       "Sobel operator at the voxels, trilinearly interpolated"},
      {"shading", "per_sample|per_voxel",
       "lit specs: the lighting evaluated at every sample, or at the voxels (their gradients: central or sobel) and "
       "its diffuse and specular factors trilinearly interpolated"},
      {"surface_step", "exact|last_sample",
       "specs with objects: the volume in front of a surface integrated up to the hit exactly (step=cells: the "
       "cell piece cut at the hit; fixed steps: a last, partial step to the hit, an isosurface of the marched field "
       "at its crossing inside the step), or only to the last sample before an opaque mesh (step=cells: the last "
       "cell boundary), as VTK's GPU ray caster, losing up to one step of volume, and under fixed steps an "
       "isosurface drawn at the first sample past its crossing (VTK's isosurface blend mode)"},
      {"isosurface", "exact|split",
       "opaque isosurfaces of a trilinear grid the ray marcher does not march: refused, or drawn as the "
       "marching-tetrahedra surface of the lattice's tet split (the trilinear surface approximated)"},
      {"preset", "vtk_gpu",
       "vtkGPUVolumeRayCastMapper's defaults: step=1vox, origin=entry, jitter=none, integration=riemann, "
       "opacity=linear, correction=on, tf_table=1024, filter=hardware, volume as stored, "
       "early_termination=1-1/255, gradient=central (other keys override)"},
  };
  return keys;
}

std::string approximationHelp() {
  return gpu::approximationHelp(approximationKeys(),
                                "step=cells,tf_table=exact,volume=r32f,early_termination=off,gradient=analytic,shading=per_sample,"
                                "surface_step=exact,isosurface=exact; with "
                                "step=D: "
                                "origin=entry,jitter=none,integration=riemann,opacity=exp,correction=on,"
                                "filter=trilinear");
}

namespace {

[[noreturn]] void badValue(const std::string& source, const std::string& key, const std::string& value) {
  gpu::badValue(approximationKeys(), source, key, value);
}

// A positive, finite number spelling all of text.
bool positiveNumber(const std::string& text, double& out) {
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return !text.empty() && ec == std::errc() && p == text.data() + text.size() && std::isfinite(out) && out > 0;
}

// The keys that say how fixed steps sample: errors with step=cells.
bool fixedStepKey(const std::string& key) {
  return key == "origin" || key == "jitter" || key == "jitter_tile" || key == "integration" || key == "opacity" ||
         key == "correction" || key == "filter";
}

}  // namespace

Approximations parseApproximations(const std::map<std::string, std::string>& settings, const std::string& source) {
  gpu::checkKeys(settings, approximationKeys(), source);
  Approximations a;
  if (auto it = settings.find("preset"); it != settings.end()) {
    if (it->second != "vtk_gpu") badValue(source, "preset", it->second);
    // vtkOpenGLGPUVolumeRayCastMapper with AutoAdjustSampleDistances on (the
    // smallest spacing in world space), its first sample a step past the
    // entry, no jittering, one sample per step, its opacity table per unit
    // distance corrected for the step, 1024-entry tables, the sampler's
    // linear filter on the data in its own type, and its early ray
    // termination.
    a.vtkPreset = true;
    a.step = Step::Fixed;
    a.stepLength = 1.0;
    a.stepInVoxels = true;
    a.opacity = OpacityModel::Linear;
    a.tfTable = 1024;
    a.filter = Filter::Hardware;
    a.volumeAsStored = true;
    a.earlyTermination = kVtkEarlyTermination;
    a.gradient = Gradient::Central;  // vtkVolumeShaderComposer's ComputeGradient: the texture one voxel either side
  }
  for (const auto& [key, value] : settings) {
    if (key == "step") {
      if (value == "cells") {
        a.step = Step::Cells;
        continue;
      }
      const bool vox = value.size() > 3 && value.compare(value.size() - 3, 3, "vox") == 0;
      double d = 0;
      if (!positiveNumber(vox ? value.substr(0, value.size() - 3) : value, d))
        throw InputError(source, key,
                         "unknown value '" + value + "'; expected cells, a positive world length (e.g. 0.25) or a "
                         "multiple of the smallest cell edge (e.g. 0.5vox)");
      a.step = Step::Fixed;
      a.stepLength = d;
      a.stepInVoxels = vox;
    } else if (key == "origin") {
      if (value == "entry") a.origin = Origin::Entry;
      else if (value == "view_planes") a.origin = Origin::ViewPlanes;
      else badValue(source, key, value);
    } else if (key == "jitter") {
      if (value == "none") a.jitter = Jitter::None;
      else if (value == "white") a.jitter = Jitter::White;
      else if (value == "blue") a.jitter = Jitter::Blue;
      else badValue(source, key, value);
    } else if (key == "jitter_tile") {
      a.jitterTile = gpu::integerSetting(source, key, value, value, 2, 128, "tile size");
    } else if (key == "integration") {
      a.preintSize = 0;
      if (value == "riemann") a.integration = Integration::Riemann;
      else if (value == "trapezoid") a.integration = Integration::Trapezoid;
      else if (value.rfind("preint:", 0) == 0) {
        a.integration = Integration::PreIntegrated;
        a.preintSize = gpu::integerSetting(source, key, value, value.substr(7), 2, 1024, "table size");
      } else badValue(source, key, value);
    } else if (key == "opacity") {
      if (value == "exp") a.opacity = OpacityModel::Exp;
      else if (value == "linear") a.opacity = OpacityModel::Linear;
      else badValue(source, key, value);
    } else if (key == "correction") {
      if (value == "on") a.correction = true;
      else if (value == "off") a.correction = false;
      else badValue(source, key, value);
    } else if (key == "tf_table") {
      a.tfTable = value == "exact" ? 0 : gpu::integerSetting(source, key, value, value, 2, 65536, "table size");
    } else if (key == "filter") {
      if (value == "trilinear") a.filter = Filter::Trilinear;
      else if (value == "hardware") a.filter = Filter::Hardware;
      else if (value == "nearest") a.filter = Filter::Nearest;
      else badValue(source, key, value);
    } else if (key == "volume") {
      a.volumeAsStored = false;
      if (value == "r32f") a.volume = VolumeFormat::R32f;
      else if (value == "r16") a.volume = VolumeFormat::R16;
      else if (value == "r8") a.volume = VolumeFormat::R8;
      else badValue(source, key, value);
    } else if (key == "early_termination") {
      double t = 0;
      if (value == "off") a.earlyTermination = 0;
      else if (positiveNumber(value, t) && t < 1) a.earlyTermination = t;
      else
        throw InputError(source, key, "unknown value '" + value + "'; expected off or an opacity A with 0 < A < 1");
    } else if (key == "gradient") {
      if (value == "analytic") a.gradient = Gradient::Analytic;
      else if (value == "central") a.gradient = Gradient::Central;
      else if (value == "sobel") a.gradient = Gradient::Sobel;
      else badValue(source, key, value);
    } else if (key == "shading") {
      if (value == "per_sample") a.shading = ShadingRate::PerSample;
      else if (value == "per_voxel") a.shading = ShadingRate::PerVoxel;
      else badValue(source, key, value);
    } else if (key == "surface_step") {
      if (value == "exact") a.surfaceStep = SurfaceStep::Exact;
      else if (value == "last_sample") a.surfaceStep = SurfaceStep::LastSample;
      else badValue(source, key, value);
    } else if (key == "isosurface") {
      if (value == "exact") a.isosurface = IsosurfaceMesh::Exact;
      else if (value == "split") a.isosurface = IsosurfaceMesh::Split;
      else badValue(source, key, value);
    }
  }
  // Nothing asked for is silently ignored.
  for (const auto& [key, value] : settings) {
    if (a.step == Step::Cells && fixedStepKey(key))
      throw InputError(source, key,
                       "applies to fixed steps (step=D, e.g. step=0.5vox); step=cells integrates every cell exactly");
    if (key == "jitter_tile" && a.jitter == Jitter::None)
      throw InputError(source, key, "sizes the jitter pattern; give jitter=white or jitter=blue with it");
  }
  if (a.shading == ShadingRate::PerVoxel && a.gradient == Gradient::Analytic)
    throw InputError(source, settings.count("gradient") ? "gradient" : "shading",
                     "shading=per_voxel lights the voxels, where the trilinear interpolant has no gradient (it kinks "
                     "there); give gradient=central or gradient=sobel with it");
  if (a.integration == Integration::PreIntegrated && a.opacity == OpacityModel::Linear)
    throw InputError(source, settings.count("opacity") ? "opacity" : "integration",
                     "preint:N tabulates exact segment integrals, the exp opacity model; use opacity=exp with it");
  return a;
}

std::map<std::string, std::string> splitApproximationList(const std::string& list) {
  return gpu::splitApproximationList(list, approximationKeys());
}

nlohmann::json toJson(const Approximations& a) {
  using nlohmann::json;
  json j;
  const bool fixed = a.step == Step::Fixed;
  if (fixed) {
    char d[32];
    std::snprintf(d, sizeof d, "%.17g", a.stepLength);
    j["step"] = std::string(d) + (a.stepInVoxels ? "vox" : "");
  } else {
    j["step"] = "cells";
  }
  j["origin"] = fixed ? json(a.origin == Origin::Entry ? "entry" : "view_planes") : json();
  const char* jitter[] = {"none", "white", "blue"};
  j["jitter"] = fixed ? json(jitter[int(a.jitter)]) : json();
  j["jitter_tile"] = fixed && a.jitter != Jitter::None ? json(a.jitterTile) : json();
  const char* integrations[] = {"riemann", "trapezoid", "preint"};
  // Built by append: GCC 12's -Wrestrict misreads ":" + std::string&& (a false positive).
  std::string integration = integrations[int(a.integration)];
  if (a.preintSize) integration.append(":").append(std::to_string(a.preintSize));
  j["integration"] = fixed ? json(integration) : json();
  j["opacity"] = fixed ? json(a.opacity == OpacityModel::Exp ? "exp" : "linear") : json();
  j["correction"] = fixed ? json(a.correction ? "on" : "off") : json();
  j["tf_table"] = a.tfTable ? json(std::to_string(a.tfTable)) : json("exact");
  const char* filter[] = {"trilinear", "hardware", "nearest"};
  j["filter"] = fixed ? json(filter[int(a.filter)]) : json();
  const char* volume[] = {"r32f", "r16", "r8"};
  j["volume"] = a.volumeAsStored ? "as_stored" : volume[int(a.volume)];
  j["early_termination"] = a.earlyTermination > 0 ? json(a.earlyTermination) : json("off");
  const char* gradient[] = {"analytic", "central", "sobel"};
  j["gradient"] = gradient[int(a.gradient)];
  j["shading"] = a.shading == ShadingRate::PerSample ? "per_sample" : "per_voxel";
  j["surface_step"] = a.surfaceStep == SurfaceStep::Exact ? "exact" : "last_sample";
  j["isosurface"] = a.isosurface == IsosurfaceMesh::Exact ? "exact" : "split";
  j["preset"] = a.vtkPreset ? json("vtk_gpu") : json();
  return j;
}

}  // namespace vkvr::raymarch
