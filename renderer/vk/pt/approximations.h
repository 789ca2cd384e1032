// The projected-tetrahedra renderer's approximation settings (`--approx
// key=value,...`, spec.renderer.approximations), parsed once into typed
// values. Every setting is independent and the default is the exact choice;
// docs/pt.md says what each value does to the image.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vk/approximation_keys.h"

namespace vkvr::pt {

enum class Integration { Exact, Psi, PreIntegrated, Average, Gouraud };
enum class TransferOrder { Post, Pre };           // tf=post|pre
enum class Interpolation { Perspective, Screen };  // interp=perspective|screen
enum class FramebufferFormat { Rgba32f, Rgba16f, Rgba8 };
enum class OpacityModel { Exp, Linear };
enum class VisibilitySort { Mpvonc, Centroid, None };
// point_light=exact|centroid: exact refuses point lights (their direction
// varies along a segment, which the fragments do not integrate); centroid
// lights each tet from its centroid.
enum class PointLight { Exact, Centroid };
// objects=exact|depth_test: each segment ends at the opaque hit, or (VTK's
// choice) a fragment whose segment starts behind it is dropped and the
// others keep their whole segment (vk/object_pass.h).
enum class ObjectDepth { Exact, DepthTest };
// isosurface=exact|split: an opaque isosurface of a trilinear grid PT does not
// project is refused (its surface is the trilinear interpolant's cubic level
// set), or drawn as the marching-tetrahedra surface of the lattice's
// conforming tet split (the linear interpolant's on the split).
enum class IsosurfaceMesh { Exact, Split };

struct Approximations {
  Integration integration = Integration::Exact;
  int tableSize = 0;  // N of psi:N / preint:N (0 otherwise)
  TransferOrder tf = TransferOrder::Post;
  Interpolation interp = Interpolation::Perspective;
  FramebufferFormat framebuffer = FramebufferFormat::Rgba32f;
  OpacityModel opacity = OpacityModel::Exp;
  VisibilitySort sort = VisibilitySort::Mpvonc;
  PointLight pointLight = PointLight::Exact;
  ObjectDepth objects = ObjectDepth::Exact;
  IsosurfaceMesh isosurface = IsosurfaceMesh::Exact;
  // VTK stores vertex colours and attenuations as 8-bit values; only
  // preset=vtk turns this on.
  bool quantizeVertexColors = false;
};

using gpu::ApproximationKey;  // vk/approximation_keys.h
const std::vector<ApproximationKey>& approximationKeys();
std::string approximationHelp();  // one line per key

// Parses key -> value settings. "preset=vtk" is applied first, explicit keys
// override it. Throws InputError (file = source, where = the key) naming the
// valid keys or values for anything unknown.
Approximations parseApproximations(const std::map<std::string, std::string>& settings,
                                   const std::string& source = "--approx");

// Splits "k=v,k2=v2" into a map (InputError for an item without '=' or a
// repeated key).
std::map<std::string, std::string> splitApproximationList(const std::string& list);

// The resolved settings, every key explicit (for the EXR header).
nlohmann::json toJson(const Approximations& a);

}  // namespace vkvr::pt
