// The generation specification (Williams & Uselton 1996, Section 3): every
// parameter that defines a volume-rendered image, parsed once from JSON into
// typed values before any rendering starts. specs/README.md documents the
// format and its meanings; specs/schema.json is its JSON Schema.
//
// Contract for the rest of vkvr: fields may be added, never renamed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

namespace vkvr {

enum class FieldLocation { Vertex, Cell };
enum class Projection { Orthographic, Perspective };
enum class OpticalModel { AbsorptionEmission, EmissionOnly, AbsorptionOnly };
// williams_max: g = kappa * tau (the colour table gives kappa);
// wilhelms_van_gelder: g = c (the colour table is the glow itself).
enum class Glow { WilliamsMax, WilhelmsVanGelder };
enum class BackgroundType { Solid, Checkerboard };
enum class SamplePoint { Center, Corner };
enum class ImageOrigin { TopLeft, BottomLeft };
enum class Handedness { Right, Left };

struct MirrorSpec {
  int axis = 0;         // 0 = x, 1 = y, 2 = z
  double offset = 0.0;  // the mirror plane is axis = offset (after the transform)
  bool operator==(const MirrorSpec&) const = default;
};

struct GridSpec {
  std::filesystem::path path;           // resolved against the spec file's folder
  std::filesystem::path solution_path;  // PLOT3D q file (empty otherwise)
  std::string format;                   // "vtk", "vtu", "off", "plot3d", "ucd"
  std::string field;                    // field name (or derived quantity name)
  FieldLocation location = FieldLocation::Vertex;
  int time_step = 0;
  glm::dmat4 transform{1.0};  // column-major glm; JSON holds it row-major
  std::vector<MirrorSpec> symmetry;
  std::optional<std::string> derived;  // e.g. "velocity_magnitude", "pressure"
  // Format-specific reader settings (e.g. PLOT3D "iblank": "auto"), as strings.
  std::map<std::string, std::string> reader_options;
  // What to do with NaN/Inf scalars: "error" (refuse, with their count) or
  // "zero" (replace by 0 and report the count).
  std::string nonfinite = "error";
  // Intra-cell interpolation (the paper's "intra-cell interpolation
  // information"): "linear" in each tetrahedron of the conforming tet split,
  // or "trilinear" in each cell of a lattice (regular and rectilinear grids
  // only; rendered by the exact integrator). Cell data: constant per cell.
  std::string interpolation = "linear";
  bool operator==(const GridSpec&) const = default;
};

struct DatasetSpec {
  std::vector<GridSpec> grids;
  std::string coordinate_system = "cartesian";
  Handedness handedness = Handedness::Right;
  std::string precision = "float64";
  bool operator==(const DatasetSpec&) const = default;
};

struct TransferPoint {
  double s = 0.0;
  glm::dvec3 color{0.0};   // kappa (williams_max) or glow (wilhelms_van_gelder)
  double extinction = 0.0; // tau, per unit world length
  bool operator==(const TransferPoint&) const = default;
};

// Exactly the paper's table: below s_1 the first entry, above s_n the last,
// linear in between; two consecutive entries with equal s are a discontinuity.
struct TransferFunctionSpec {
  std::string color_model = "rgb";
  std::vector<TransferPoint> points;
  bool operator==(const TransferFunctionSpec&) const = default;
};

struct BackgroundSpec {
  BackgroundType type = BackgroundType::Solid;
  glm::dvec3 color{0.0};
  glm::dvec3 color2{1.0};   // checkerboard only
  double square_size = 16;  // checkerboard square side, in pixels
  bool operator==(const BackgroundSpec&) const = default;
};

struct LightingSpec {
  std::string model = "none";  // vkvr renders unshaded volumes; stated, not implied
  glm::dvec3 ambient{0.0};
  struct Light {
    std::string type;  // "directional" | "point"
    glm::dvec3 position_or_direction{0.0};
    glm::dvec3 color{1.0};
    bool operator==(const Light&) const = default;
  };
  std::vector<Light> lights;
  bool operator==(const LightingSpec&) const = default;
};

struct ObjectSpec {
  std::string type;  // e.g. "opaque_mesh"; renderers refuse types they cannot draw
  std::filesystem::path path;
  glm::dvec3 color{1.0};
  bool operator==(const ObjectSpec&) const = default;
};

struct ViewSpec {
  Projection projection = Projection::Orthographic;
  glm::dvec3 eye{0, 0, 5}, look_at{0, 0, 0}, up{0, 1, 0};
  double left = -1, right = 1, bottom = -1, top = 1;  // window on the view plane
  double view_plane_distance = 1.0;
  double near = 0.01, far = 100.0;  // depth range along -w
  Handedness handedness = Handedness::Right;
  bool operator==(const ViewSpec&) const = default;
};

struct OpticalModelSpec {
  OpticalModel model = OpticalModel::AbsorptionEmission;
  Glow glow = Glow::WilliamsMax;
  bool operator==(const OpticalModelSpec&) const = default;
};

struct ImageSpec {
  int width = 512, height = 512;
  SamplePoint sample = SamplePoint::Center;
  ImageOrigin origin = ImageOrigin::TopLeft;
  int samples_per_pixel = 1;  // N: an N x N stratified pattern when N > 1
  std::string format = "exr";
  // Pixel values as stored: raw linear intensities (no gamma, no tone
  // mapping), single-precision floats, losslessly stored.
  std::string pixel_type = "float32";
  bool operator==(const ImageSpec&) const = default;
};

struct RendererSpec {
  std::string method = "exact";                      // "exact" | "pt"
  std::map<std::string, std::string> approximations; // PT settings, key -> value
  bool operator==(const RendererSpec&) const = default;
};

// Refusals before allocation, so an absurd request fails clearly instead of
// exhausting memory. Overridable in the spec.
struct LimitsSpec {
  int64_t max_pixels = int64_t(1) << 26;  // 8192 x 8192
  int64_t max_cells = 50'000'000;         // tetrahedra after splitting
  bool operator==(const LimitsSpec&) const = default;
};

struct Spec {
  int spec_version = 1;
  DatasetSpec dataset;
  TransferFunctionSpec transfer_function;
  BackgroundSpec background;
  LightingSpec lighting;
  std::vector<ObjectSpec> objects;
  ViewSpec view;
  OpticalModelSpec optical_model;
  ImageSpec image;
  RendererSpec renderer;
  LimitsSpec limits;
  std::filesystem::path source;  // the spec file it came from (for messages)
  std::string description;       // free text: what the image is for
  bool operator==(const Spec&) const = default;
};

// Reads, validates and resolves a spec file. Throws InputError naming the file,
// the JSON path (e.g. "/view/up") and what was expected. Unknown keys are errors.
Spec loadSpec(const std::filesystem::path& file);

// The same from an already parsed document; baseDir resolves relative paths,
// sourceName is used in messages.
Spec parseSpec(const nlohmann::json& doc, const std::filesystem::path& baseDir,
               const std::string& sourceName);

// Checks that referenced files exist (loadSpec does this; parseSpec does not,
// so that specs can be tested without data).
void checkSpecFiles(const Spec& spec);

// The fully resolved spec with every default explicit (paths absolute).
nlohmann::json toJson(const Spec& spec);
std::string toJsonString(const Spec& spec);  // compact, stable key order

// The spec's spelling of each enumerator (e.g. "orthographic", "top_left").
const char* toString(FieldLocation v);
const char* toString(Projection v);
const char* toString(OpticalModel v);
const char* toString(Glow v);
const char* toString(BackgroundType v);
const char* toString(SamplePoint v);
const char* toString(ImageOrigin v);
const char* toString(Handedness v);

}  // namespace vkvr
