// The ray marcher's approximation settings (`--approx key=value,...`,
// spec.renderer.approximations), parsed once into typed values. Every key is
// independent and the default is exact: step=cells integrates each cell of
// the lattice in closed form. The other keys say how a fixed-step marcher
// samples (step=D), so they apply only to fixed steps; docs/raymarch.md says
// what each value does to the image.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vk/approximation_keys.h"

namespace vkvr::raymarch {

enum class Step { Cells, Fixed };                          // step=cells|D
enum class Origin { Entry, ViewPlanes };                   // origin=entry|view_planes
enum class Jitter { None, White, Blue };                   // jitter=none|white|blue
enum class Integration { Riemann, Trapezoid, PreIntegrated };  // integration=riemann|trapezoid|preint:N
enum class OpacityModel { Exp, Linear };                   // opacity=exp|linear
enum class Filter { Trilinear, Hardware, Nearest };        // filter=trilinear|hardware|nearest
enum class VolumeFormat { R32f, R16, R8 };                 // volume=r32f|r16|r8
enum class Gradient { Analytic, Central, Sobel };          // gradient=analytic|central|sobel
enum class ShadingRate { PerSample, PerVoxel };            // shading=per_sample|per_voxel
enum class SurfaceStep { Exact, LastSample };              // surface_step=exact|last_sample
// isosurface=exact|split: an opaque isosurface of a trilinear grid the ray
// marcher does not march is refused, or drawn as the marching-tetrahedra
// surface of the lattice's conforming tet split (PT's key, same meaning).
enum class IsosurfaceMesh { Exact, Split };

struct Approximations {
  Step step = Step::Cells;
  // step=D: the step along the ray, in world units, or (stepInVoxels) in
  // units of the lattice's smallest cell edge in world space ("0.5vox").
  double stepLength = 0;
  bool stepInVoxels = false;
  Origin origin = Origin::Entry;
  Jitter jitter = Jitter::None;
  int jitterTile = 64;  // the per-pixel offsets repeat every N x N pixels
  Integration integration = Integration::Riemann;
  int preintSize = 0;  // N of preint:N
  OpacityModel opacity = OpacityModel::Exp;
  bool correction = true;  // opacity corrected for the step length
  int tfTable = 0;         // 0: the transfer function exactly; N: baked into N entries
  Filter filter = Filter::Trilinear;
  VolumeFormat volume = VolumeFormat::R32f;
  // preset=vtk_gpu: the 3-D image in the precision the file stores (8-bit
  // data r8, 16-bit r16, else r32f), as VTK uploads it; the renderer decides.
  bool volumeAsStored = false;
  double earlyTermination = 0;  // 0: off; else stop once the accumulated opacity exceeds it
  bool vtkPreset = false;
  // Lit specs: the normal's gradient and where the lighting is evaluated
  // (docs/raymarch.md, "Shading"); analytic per_sample is the exact one.
  Gradient gradient = Gradient::Analytic;
  ShadingRate shading = ShadingRate::PerSample;
  // Specs with objects: the volume integrated up to the hit, or to the last
  // sample (cell boundary under step=cells) before an opaque mesh, and under
  // fixed steps an isosurface of the marched field at the first sample past
  // its crossing (VTK's depth image and isosurface blend mode).
  SurfaceStep surfaceStep = SurfaceStep::Exact;
  IsosurfaceMesh isosurface = IsosurfaceMesh::Exact;
};

const std::vector<gpu::ApproximationKey>& approximationKeys();
std::string approximationHelp();  // one line per key

// Parses key -> value settings. "preset=vtk_gpu" is applied first, explicit
// keys override it. Throws InputError (file = source, where = the key) for an
// unknown key or value, naming the valid ones, and for a fixed-step key given
// with step=cells, jitter_tile without jitter or shading=per_voxel with
// gradient=analytic (nothing asked for is ignored).
Approximations parseApproximations(const std::map<std::string, std::string>& settings,
                                   const std::string& source = "--approx");

// Splits "k=v,k2=v2" into a map (InputError naming the valid keys).
std::map<std::string, std::string> splitApproximationList(const std::string& list);

// The settings, every key explicit (null where it does not apply: the
// fixed-step keys with step=cells, jitter_tile without jitter).
nlohmann::json toJson(const Approximations& a);

// VTK's early termination (vtkGPUVolumeRayCastMapper stops a ray once its
// opacity passes 1 - 1/255).
inline constexpr double kVtkEarlyTermination = 1.0 - 1.0 / 255.0;

}  // namespace vkvr::raymarch
