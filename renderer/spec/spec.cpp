// Parsing, validation and resolution of the generation specification
// (specs/README.md is the format's documentation; keep the two in step).
//
// The document is read once, section by section, into the typed Spec. Every
// object is read through SpecObject, which remembers the keys it handed out;
// a key nobody read is an error (pbrt's ReportUnused), so a misspelt key can
// never be silently ignored.
#include "spec/spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "spec/render_method.h"
#include "util/error.h"

namespace vkvr {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int kSpecVersion = 1;

// Where we are: the file (for messages) and the folder relative paths start from.
struct Context {
  std::string source;
  fs::path baseDir;
};

[[noreturn]] void fail(const Context& ctx, const std::string& pointer, const std::string& what) {
  throw InputError(ctx.source, pointer.empty() ? "/" : pointer, what);
}

// RFC 6901 escaping of one reference token.
std::string pointerToken(const std::string& key) {
  std::string t;
  for (char c : key) {
    if (c == '~') t += "~0";
    else if (c == '/') t += "~1";
    else t += c;
  }
  return t;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

// Shortest text that reads back as the same double (1 rather than 1.0).
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string describeType(const json& j) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return "a non-finite number";
  return std::string("a value of type ") + j.type_name();
}

// A JSON object being read; finish() rejects every key that was not read.
class SpecObject {
 public:
  SpecObject(const Context& ctx, const json& j, std::string pointer, std::vector<std::string> keys)
      : ctx_(ctx), j_(j), pointer_(std::move(pointer)), keys_(std::move(keys)) {
    if (!j.is_object())
      fail(ctx_, pointer_, "expected an object with keys " + joinNames(keys_) + ", got " + describeType(j));
  }

  bool has(const std::string& key) const { return j_.contains(key); }
  std::string at(const std::string& key) const { return pointer_ + "/" + pointerToken(key); }
  const std::string& pointer() const { return pointer_; }
  const Context& context() const { return ctx_; }

  // The value of key (marked as read), or nullptr when absent.
  const json* get(const std::string& key) {
    read_.push_back(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& require(const std::string& key, const std::string& expected) {
    const json* v = get(key);
    if (!v) fail(ctx_, at(key), "missing; expected " + expected);
    return *v;
  }
  // A key that is valid only in another variant of this object.
  void forbid(const std::string& key, const std::string& why) {
    if (has(key)) fail(ctx_, at(key), why);
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (std::find(read_.begin(), read_.end(), it.key()) != read_.end()) continue;
      fail(ctx_, at(it.key()), "unknown key; expected one of " + joinNames(keys_));
    }
  }

 private:
  const Context& ctx_;
  const json& j_;
  std::string pointer_;
  std::vector<std::string> keys_;
  std::vector<std::string> read_;
};

// ---- typed values --------------------------------------------------------

double readNumber(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_number()) fail(ctx, ptr, "expected a number, got " + describeType(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(ctx, ptr, "expected a finite number, got " + num(v));
  return v;
}

int64_t readInteger(const Context& ctx, const json& j, const std::string& ptr, int64_t min,
                    int64_t max = std::numeric_limits<int64_t>::max()) {
  int64_t v = 0;
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(std::numeric_limits<int64_t>::max()))
      fail(ctx, ptr, "expected an integer <= " + std::to_string(max) + ", got " + j.dump());
    v = j.get<int64_t>();
  } else if (j.is_number_float()) {
    // JSON Schema counts 512.0 as an integer; so do we.
    const double d = j.get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || std::fabs(d) > 9.0e18)
      fail(ctx, ptr, "expected an integer, got " + j.dump());
    v = int64_t(d);
  } else {
    fail(ctx, ptr, "expected an integer, got " + describeType(j));
  }
  if (v < min) fail(ctx, ptr, "expected an integer >= " + std::to_string(min) + ", got " + std::to_string(v));
  if (v > max) fail(ctx, ptr, "expected an integer <= " + std::to_string(max) + ", got " + std::to_string(v));
  return v;
}

std::string readString(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_string()) fail(ctx, ptr, "expected a string, got " + describeType(j));
  return j.get<std::string>();
}

template <class E>
struct EnumName {
  const char* name;
  E value;
};

template <class E, size_t N>
E readEnum(const Context& ctx, const json& j, const std::string& ptr, const EnumName<E> (&names)[N]) {
  std::vector<std::string> valid;
  for (const auto& n : names) valid.push_back(n.name);
  if (!j.is_string()) fail(ctx, ptr, "expected one of " + joinNames(valid) + ", got " + describeType(j));
  const std::string s = j.get<std::string>();
  for (const auto& n : names)
    if (s == n.name) return n.value;
  fail(ctx, ptr, "unknown value \"" + s + "\"; expected one of " + joinNames(valid));
}

// A string that must be one of a fixed list (for fields kept as strings).
std::string readChoice(const Context& ctx, const json& j, const std::string& ptr,
                       const std::vector<std::string>& valid) {
  if (!j.is_string()) fail(ctx, ptr, "expected one of " + joinNames(valid) + ", got " + describeType(j));
  const std::string s = j.get<std::string>();
  if (std::find(valid.begin(), valid.end(), s) == valid.end())
    fail(ctx, ptr, "unknown value \"" + s + "\"; expected one of " + joinNames(valid));
  return s;
}

glm::dvec3 readVec3(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_array() || j.size() != 3)
    fail(ctx, ptr, "expected an array of 3 numbers, got " +
                       (j.is_array() ? "an array of " + std::to_string(j.size()) : describeType(j)));
  glm::dvec3 v;
  for (int k = 0; k < 3; ++k) v[k] = readNumber(ctx, j[size_t(k)], ptr + "/" + std::to_string(k));
  return v;
}

glm::dvec3 readColor(const Context& ctx, const json& j, const std::string& ptr) {
  const glm::dvec3 c = readVec3(ctx, j, ptr);
  for (int k = 0; k < 3; ++k)
    if (c[k] < 0) fail(ctx, ptr + "/" + std::to_string(k), "expected a colour component >= 0, got " + num(c[k]));
  return c;
}

std::map<std::string, std::string> readStringMap(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_object()) fail(ctx, ptr, "expected an object of string values, got " + describeType(j));
  std::map<std::string, std::string> m;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = ptr + "/" + pointerToken(it.key());
    if (!it->is_string()) fail(ctx, p, "expected a string value, got " + describeType(*it));
    m[it.key()] = it->get<std::string>();
  }
  return m;
}

const json& readArray(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_array()) fail(ctx, ptr, "expected an array, got " + describeType(j));
  return j;
}

fs::path resolvePath(const Context& ctx, const json& j, const std::string& ptr) {
  const std::string s = readString(ctx, j, ptr);
  if (s.empty()) fail(ctx, ptr, "expected a file path, got an empty string");
  fs::path p(s);
  if (p.is_relative()) p = ctx.baseDir / p;
  return fs::absolute(p).lexically_normal();
}

// ---- enumerations --------------------------------------------------------

constexpr EnumName<FieldLocation> kLocations[] = {{"vertex", FieldLocation::Vertex}, {"cell", FieldLocation::Cell}};
constexpr EnumName<Projection> kProjections[] = {{"orthographic", Projection::Orthographic},
                                                 {"perspective", Projection::Perspective}};
constexpr EnumName<OpticalModel> kModels[] = {{"absorption_emission", OpticalModel::AbsorptionEmission},
                                              {"emission_only", OpticalModel::EmissionOnly},
                                              {"absorption_only", OpticalModel::AbsorptionOnly}};
constexpr EnumName<Glow> kGlows[] = {{"williams_max", Glow::WilliamsMax},
                                     {"wilhelms_van_gelder", Glow::WilhelmsVanGelder}};
constexpr EnumName<BackgroundType> kBackgrounds[] = {{"solid", BackgroundType::Solid},
                                                     {"checkerboard", BackgroundType::Checkerboard}};
constexpr EnumName<SamplePoint> kSamples[] = {{"center", SamplePoint::Center}, {"corner", SamplePoint::Corner}};
constexpr EnumName<ImageOrigin> kOrigins[] = {{"top_left", ImageOrigin::TopLeft},
                                              {"bottom_left", ImageOrigin::BottomLeft}};
constexpr EnumName<Handedness> kHandedness[] = {{"right", Handedness::Right}, {"left", Handedness::Left}};

template <class E, size_t N>
const char* nameOf(E v, const EnumName<E> (&names)[N]) {
  for (const auto& n : names)
    if (n.value == v) return n.name;
  return "?";
}

const std::vector<std::string> kFormats = {"vtk", "vtu", "vti", "vtr", "nrrd", "nifti", "slc", "off", "ucd", "plot3d"};
// The formats that can hold a regular or rectilinear lattice (legacy vtk only
// for STRUCTURED_POINTS and RECTILINEAR_GRID, which loadVolumes checks).
const std::vector<std::string> kLatticeFormats = {"vtk", "vti", "vtr", "nrrd", "nifti", "slc"};
const std::vector<std::string> kMirrorAxes = {"x", "y", "z"};

// ---- sections ------------------------------------------------------------

glm::dmat4 readTransform(const Context& ctx, const json& j, const std::string& ptr) {
  if (!j.is_array() || j.size() != 16)
    fail(ctx, ptr, "expected 16 finite numbers (a row-major 4x4 matrix), got " +
                       (j.is_array() ? "an array of " + std::to_string(j.size()) : describeType(j)));
  double a[16];
  for (int k = 0; k < 16; ++k) a[k] = readNumber(ctx, j[size_t(k)], ptr + "/" + std::to_string(k));
  if (a[12] != 0 || a[13] != 0 || a[14] != 0 || a[15] != 1)
    fail(ctx, ptr, "expected an affine transform (last row 0 0 0 1), got last row " + num(a[12]) + " " +
                       num(a[13]) + " " + num(a[14]) + " " + num(a[15]));
  glm::dmat4 m(1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = a[4 * r + c];  // glm indexes [column][row]
  // Relative to the column lengths, so that uniform scaling never looks singular.
  const double scale = glm::length(glm::dvec3(m[0])) * glm::length(glm::dvec3(m[1])) * glm::length(glm::dvec3(m[2]));
  if (!(scale > 0) || std::fabs(glm::determinant(glm::dmat3(m))) <= 1e-12 * scale)
    fail(ctx, ptr, "expected an invertible transform, got a singular matrix");
  return m;
}

GridSpec readGrid(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr,
               {"path", "solution", "format", "field", "location", "time_step", "transform", "symmetry", "derived",
                "interpolation", "reader_options", "nonfinite"});
  GridSpec g;
  g.format = readChoice(ctx, o.require("format", "one of " + joinNames(kFormats)), o.at("format"), kFormats);
  g.path = resolvePath(ctx, o.require("path", "the data file's path"), o.at("path"));
  if (g.format == "plot3d")
    g.solution_path = resolvePath(ctx, o.require("solution", "the PLOT3D solution (q) file's path"), o.at("solution"));
  else
    o.forbid("solution", "a solution file is read only with format \"plot3d\"");
  if (const json* v = o.get("derived"); v && !v->is_null()) {
    g.derived = readString(ctx, *v, o.at("derived"));
    if (g.derived->empty()) fail(ctx, o.at("derived"), "expected null or the name of a derived quantity");
  }
  if (const json* v = o.get("field")) {
    g.field = readString(ctx, *v, o.at("field"));
    if (g.field.empty()) fail(ctx, o.at("field"), "expected a field name, got an empty string");
    if (g.derived && g.field != *g.derived)
      fail(ctx, o.at("field"), "expected the derived quantity's name \"" + *g.derived + "\" (or no field key)");
  } else if (g.derived) {
    g.field = *g.derived;
  } else {
    fail(ctx, o.at("field"), "missing; expected the name of the scalar field (or a \"derived\" quantity)");
  }
  if (const json* v = o.get("location")) g.location = readEnum(ctx, *v, o.at("location"), kLocations);
  if (const json* v = o.get("time_step")) {
    g.time_step = int(readInteger(ctx, *v, o.at("time_step"), 0, std::numeric_limits<int>::max()));
    // Stated, as the paper asks; every supported format holds a single step.
    if (g.time_step != 0)
      fail(ctx, o.at("time_step"), "expected 0: the supported formats hold a single time step, got " +
                                       std::to_string(g.time_step));
  }
  if (const json* v = o.get("transform")) g.transform = readTransform(ctx, *v, o.at("transform"));
  if (const json* v = o.get("symmetry")) {
    const json& a = readArray(ctx, *v, o.at("symmetry"));
    for (size_t k = 0; k < a.size(); ++k) {
      SpecObject m(ctx, a[k], o.at("symmetry") + "/" + std::to_string(k), {"mirror", "offset"});
      MirrorSpec ms;
      const std::string axis = readChoice(ctx, m.require("mirror", "one of x, y, z"), m.at("mirror"), kMirrorAxes);
      ms.axis = axis[0] - 'x';
      if (const json* off = m.get("offset")) ms.offset = readNumber(ctx, *off, m.at("offset"));
      m.finish();
      g.symmetry.push_back(ms);
    }
  }
  if (const json* v = o.get("interpolation")) {
    g.interpolation = readChoice(ctx, *v, o.at("interpolation"), {"linear", "trilinear"});
    if (g.interpolation == "trilinear" &&
        std::find(kLatticeFormats.begin(), kLatticeFormats.end(), g.format) == kLatticeFormats.end())
      fail(ctx, o.at("interpolation"), "trilinear interpolation needs a regular or rectilinear grid (formats " +
                                           joinNames(kLatticeFormats) + "); format \"" + g.format +
                                           "\" holds unstructured or curvilinear cells: use \"linear\"");
  }
  if (const json* v = o.get("reader_options")) {
    g.reader_options = readStringMap(ctx, *v, o.at("reader_options"));
    if (!g.reader_options.empty() && g.format != "plot3d")
      fail(ctx, o.at("reader_options"), "the " + g.format + " reader takes no options (only plot3d's: iblank, "
                                        "multigrid, gamma); remove them");
  }
  if (const json* v = o.get("nonfinite")) g.nonfinite = readChoice(ctx, *v, o.at("nonfinite"), {"error", "zero"});
  o.finish();
  return g;
}

DatasetSpec readDataset(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"grids", "coordinate_system", "handedness", "precision"});
  DatasetSpec d;
  const json& grids = readArray(ctx, o.require("grids", "an array of grids"), o.at("grids"));
  if (grids.empty()) fail(ctx, o.at("grids"), "expected at least one grid");
  for (size_t k = 0; k < grids.size(); ++k) d.grids.push_back(readGrid(ctx, grids[k], o.at("grids") + "/" + std::to_string(k)));
  if (const json* v = o.get("coordinate_system"))
    d.coordinate_system = readChoice(ctx, *v, o.at("coordinate_system"), {"cartesian"});
  if (const json* v = o.get("handedness")) d.handedness = readEnum(ctx, *v, o.at("handedness"), kHandedness);
  if (const json* v = o.get("precision")) d.precision = readChoice(ctx, *v, o.at("precision"), {"float32", "float64"});
  o.finish();
  // vkvr renders the file's coordinates as they are: left-handed data drawn
  // through a handedness-keeping transform would come out mirrored.
  if (d.handedness == Handedness::Left)
    for (size_t k = 0; k < d.grids.size(); ++k)
      if (glm::determinant(glm::dmat3(d.grids[k].transform)) > 0)
        fail(ctx, o.at("handedness"),
             "left-handed data are not converted, and grid " + std::to_string(k) +
                 "'s transform keeps the handedness, so its image would be mirrored; give it a transform of "
                 "negative determinant (e.g. z -> -z) that takes the data into the right-handed world");
  return d;
}

TransferFunctionSpec readTransferFunction(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"color_model", "points"});
  TransferFunctionSpec t;
  if (const json* v = o.get("color_model")) t.color_model = readChoice(ctx, *v, o.at("color_model"), {"rgb"});
  const json& pts = readArray(ctx, o.require("points", "an array of {s, color, extinction}"), o.at("points"));
  if (pts.empty()) fail(ctx, o.at("points"), "expected at least one transfer-function entry");
  for (size_t k = 0; k < pts.size(); ++k) {
    SpecObject p(ctx, pts[k], o.at("points") + "/" + std::to_string(k), {"s", "color", "extinction"});
    TransferPoint tp;
    tp.s = readNumber(ctx, p.require("s", "the scalar value"), p.at("s"));
    tp.color = readColor(ctx, p.require("color", "an RGB colour"), p.at("color"));
    tp.extinction = readNumber(ctx, p.require("extinction", "the extinction coefficient"), p.at("extinction"));
    if (tp.extinction < 0)
      fail(ctx, p.at("extinction"), "expected an extinction coefficient >= 0, got " + num(tp.extinction));
    p.finish();
    if (k > 0 && tp.s < t.points.back().s)
      fail(ctx, p.at("s"), "the table must be sorted: s must be non-decreasing, got " + num(tp.s) +
                               " after " + num(t.points.back().s));
    if (k > 1 && tp.s == t.points[k - 1].s && tp.s == t.points[k - 2].s)
      fail(ctx, p.at("s"), "at most two consecutive entries may share s (a discontinuity); this is the third with s = " +
                               num(tp.s));
    t.points.push_back(tp);
  }
  o.finish();
  return t;
}

BackgroundSpec readBackground(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"type", "color", "color2", "square_size"});
  BackgroundSpec b;
  if (const json* v = o.get("type")) b.type = readEnum(ctx, *v, o.at("type"), kBackgrounds);
  if (const json* v = o.get("color")) b.color = readColor(ctx, *v, o.at("color"));
  if (b.type == BackgroundType::Checkerboard) {
    if (const json* v = o.get("color2")) b.color2 = readColor(ctx, *v, o.at("color2"));
    if (const json* v = o.get("square_size")) {
      b.square_size = readNumber(ctx, *v, o.at("square_size"));
      if (b.square_size <= 0) fail(ctx, o.at("square_size"), "expected a square size > 0 pixels, got " + v->dump());
    }
  } else {
    o.forbid("color2", "only a \"checkerboard\" background has a second colour");
    o.forbid("square_size", "only a \"checkerboard\" background has a square size");
  }
  o.finish();
  return b;
}

LightingSpec readLighting(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"model", "ambient", "lights"});
  LightingSpec l;
  if (const json* v = o.get("model"))
    l.model = readChoice(ctx, *v, o.at("model"), {"none", "lambert", "phong", "blinn_phong"});
  if (const json* v = o.get("ambient")) l.ambient = readColor(ctx, *v, o.at("ambient"));
  if (const json* v = o.get("lights")) {
    const json& a = readArray(ctx, *v, o.at("lights"));
    for (size_t k = 0; k < a.size(); ++k) {
      SpecObject s(ctx, a[k], o.at("lights") + "/" + std::to_string(k), {"type", "direction", "position", "color"});
      LightingSpec::Light light;
      light.type = readChoice(ctx, s.require("type", "directional or point"), s.at("type"), {"directional", "point"});
      const std::string where = light.type == "directional" ? "direction" : "position";
      s.forbid(light.type == "directional" ? "position" : "direction",
               "a " + light.type + " light has a " + where + " only");
      light.position_or_direction = readVec3(ctx, s.require(where, "a 3-vector"), s.at(where));
      if (light.type == "directional" && glm::length(light.position_or_direction) == 0)
        fail(ctx, s.at(where), "expected a non-zero direction");
      if (const json* c = s.get("color")) light.color = readColor(ctx, *c, s.at("color"));
      s.finish();
      l.lights.push_back(light);
    }
  }
  o.finish();
  // Under "none" no light reaches the volume: lights stated with it would be ignored.
  const std::string unlit = "has no effect with model \"none\" (unshaded volumes); remove it, or state the "
                            "model it lights with (which vkvr's renderers refuse)";
  if (l.model == "none" && !l.lights.empty()) fail(ctx, o.at("lights"), unlit);
  if (l.model == "none" && l.ambient != glm::dvec3(0.0)) fail(ctx, o.at("ambient"), unlit);
  return l;
}

std::vector<ObjectSpec> readObjects(const Context& ctx, const json& j, const std::string& ptr) {
  const json& a = readArray(ctx, j, ptr);
  std::vector<ObjectSpec> objects;
  for (size_t k = 0; k < a.size(); ++k) {
    SpecObject o(ctx, a[k], ptr + "/" + std::to_string(k), {"type", "path", "color"});
    ObjectSpec obj;
    obj.type = readChoice(ctx, o.require("type", "opaque_mesh"), o.at("type"), {"opaque_mesh"});
    obj.path = resolvePath(ctx, o.require("path", "the surface mesh's path"), o.at("path"));
    if (const json* v = o.get("color")) obj.color = readColor(ctx, *v, o.at("color"));
    o.finish();
    objects.push_back(obj);
  }
  return objects;
}

ViewSpec readView(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr,
               {"projection", "eye", "look_at", "up", "window", "view_plane_distance", "near", "far", "handedness"});
  ViewSpec v;
  if (const json* x = o.get("projection")) v.projection = readEnum(ctx, *x, o.at("projection"), kProjections);
  if (const json* x = o.get("eye")) v.eye = readVec3(ctx, *x, o.at("eye"));
  if (const json* x = o.get("look_at")) v.look_at = readVec3(ctx, *x, o.at("look_at"));
  if (const json* x = o.get("up")) v.up = readVec3(ctx, *x, o.at("up"));
  if (const json* x = o.get("window")) {
    SpecObject w(ctx, *x, o.at("window"), {"left", "right", "bottom", "top"});
    if (const json* y = w.get("left")) v.left = readNumber(ctx, *y, w.at("left"));
    if (const json* y = w.get("right")) v.right = readNumber(ctx, *y, w.at("right"));
    if (const json* y = w.get("bottom")) v.bottom = readNumber(ctx, *y, w.at("bottom"));
    if (const json* y = w.get("top")) v.top = readNumber(ctx, *y, w.at("top"));
    w.finish();
  }
  if (const json* x = o.get("view_plane_distance")) v.view_plane_distance = readNumber(ctx, *x, o.at("view_plane_distance"));
  if (const json* x = o.get("near")) v.near = readNumber(ctx, *x, o.at("near"));
  if (const json* x = o.get("far")) v.far = readNumber(ctx, *x, o.at("far"));
  if (const json* x = o.get("handedness")) v.handedness = readEnum(ctx, *x, o.at("handedness"), kHandedness);
  o.finish();

  const std::string window = o.at("window");
  if (!(v.left < v.right))
    fail(ctx, window, "empty window: expected left < right, got left = " + num(v.left) +
                          ", right = " + num(v.right));
  if (!(v.bottom < v.top))
    fail(ctx, window, "empty window: expected bottom < top, got bottom = " + num(v.bottom) +
                          ", top = " + num(v.top));
  const glm::dvec3 d = v.eye - v.look_at;
  if (glm::length(d) == 0) fail(ctx, o.at("look_at"), "equals eye; expected a look-at point different from the eye");
  if (glm::length(v.up) == 0) fail(ctx, o.at("up"), "expected a non-zero up vector");
  if (glm::length(glm::cross(glm::normalize(v.up), glm::normalize(d))) < 1e-9)
    fail(ctx, o.at("up"), "up is parallel to the view direction (eye - look_at); expected a vector not parallel to it");
  if (!(v.view_plane_distance > 0))
    fail(ctx, o.at("view_plane_distance"), "expected a distance > 0, got " + num(v.view_plane_distance));
  if (v.projection == Projection::Perspective && !(v.near > 0))
    fail(ctx, o.at("near"), "expected near > 0 for a perspective projection, got " + num(v.near));
  if (!(v.near < v.far))
    fail(ctx, o.at("far"), "expected far > near, got near = " + num(v.near) + ", far = " + num(v.far));
  if (v.projection == Projection::Orthographic && v.view_plane_distance != ViewSpec{}.view_plane_distance)
    fail(ctx, o.at("view_plane_distance"),
         "has no effect on an orthographic projection (the window alone fixes the image); remove it, or set "
         "\"projection\": \"perspective\"");
  return v;
}

OpticalModelSpec readOpticalModel(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"model", "glow"});
  OpticalModelSpec m;
  if (const json* v = o.get("model")) m.model = readEnum(ctx, *v, o.at("model"), kModels);
  if (const json* v = o.get("glow")) m.glow = readEnum(ctx, *v, o.at("glow"), kGlows);
  o.finish();
  return m;
}

ImageSpec readImage(const Context& ctx, const json& j, const std::string& ptr, const LimitsSpec& limits) {
  SpecObject o(ctx, j, ptr, {"width", "height", "sample", "origin", "samples_per_pixel", "format", "pixel_type"});
  ImageSpec im;
  constexpr int64_t kMaxInt = std::numeric_limits<int>::max();
  if (const json* v = o.get("width")) im.width = int(readInteger(ctx, *v, o.at("width"), 1, kMaxInt));
  if (const json* v = o.get("height")) im.height = int(readInteger(ctx, *v, o.at("height"), 1, kMaxInt));
  if (const json* v = o.get("sample")) im.sample = readEnum(ctx, *v, o.at("sample"), kSamples);
  if (const json* v = o.get("origin")) im.origin = readEnum(ctx, *v, o.at("origin"), kOrigins);
  if (const json* v = o.get("samples_per_pixel"))
    im.samples_per_pixel = int(readInteger(ctx, *v, o.at("samples_per_pixel"), 1, 1 << 15));
  if (const json* v = o.get("format")) im.format = readChoice(ctx, *v, o.at("format"), {"exr"});
  if (const json* v = o.get("pixel_type")) im.pixel_type = readChoice(ctx, *v, o.at("pixel_type"), {"float32"});
  o.finish();
  if (im.samples_per_pixel > 1 && im.sample == SamplePoint::Corner)
    fail(ctx, o.at("sample"), "has no effect with samples_per_pixel " + std::to_string(im.samples_per_pixel) +
                                  " (the sub-pixel centres are averaged); remove it, or set samples_per_pixel 1");
  const int64_t pixels = int64_t(im.width) * int64_t(im.height);
  if (pixels > limits.max_pixels)
    fail(ctx, ptr, "image of " + std::to_string(im.width) + " x " + std::to_string(im.height) + " = " +
                       std::to_string(pixels) + " pixels exceeds limits.max_pixels = " +
                       std::to_string(limits.max_pixels));
  return im;
}

RendererSpec readRenderer(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"method", "approximations"});
  RendererSpec r;
  std::vector<std::string> methods;
  for (const RenderMethod& m : renderMethods()) methods.emplace_back(m.name);
  if (const json* v = o.get("method")) r.method = readChoice(ctx, *v, o.at("method"), methods);
  if (const json* v = o.get("approximations")) r.approximations = readStringMap(ctx, *v, o.at("approximations"));
  o.finish();
  // Settings the method would not read are refused, not ignored.
  if (!r.approximations.empty() && !findRenderMethod(r.method)->approximations)
    fail(ctx, o.at("approximations"),
         "approximations apply to method " + methodsWith(&RenderMethod::approximations) + ", and this spec's method is " +
             r.method + (o.has("method") ? "" : " (the default)") + "; set the method to " +
             methodsWith(&RenderMethod::approximations) + ", or remove the approximations");
  return r;
}

LimitsSpec readLimits(const Context& ctx, const json& j, const std::string& ptr) {
  SpecObject o(ctx, j, ptr, {"max_pixels", "max_cells"});
  LimitsSpec l;
  if (const json* v = o.get("max_pixels")) l.max_pixels = readInteger(ctx, *v, o.at("max_pixels"), 1);
  if (const json* v = o.get("max_cells")) l.max_cells = readInteger(ctx, *v, o.at("max_cells"), 1);
  o.finish();
  return l;
}

// ---- output --------------------------------------------------------------

json vec3Json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

std::string pathString(const fs::path& p) { return fs::absolute(p).lexically_normal().generic_string(); }

json gridJson(const GridSpec& g) {
  json t = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.push_back(g.transform[c][r]);
  json sym = json::array();
  for (const auto& m : g.symmetry) sym.push_back({{"mirror", std::string(1, char('x' + m.axis))}, {"offset", m.offset}});
  json j = {{"path", pathString(g.path)},
            {"format", g.format},
            {"field", g.field},
            {"location", toString(g.location)},
            {"time_step", g.time_step},
            {"transform", t},
            {"symmetry", sym},
            {"derived", g.derived ? json(*g.derived) : json(nullptr)},
            {"interpolation", g.interpolation},
            {"reader_options", json(g.reader_options)},
            {"nonfinite", g.nonfinite}};
  if (g.format == "plot3d") j["solution"] = pathString(g.solution_path);
  return j;
}

// nlohmann keeps the last of duplicate keys silently; a spec saying "near"
// twice is ambiguous, so the parse callback tracks the JSON path and refuses.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const Context& ctx) : ctx_(ctx) {}

  bool operator()(int, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back({false, 0, {}, {}}); break;
      case E::array_start: frames_.push_back({true, 0, {}, {}}); break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) fail(ctx_, pointer(), "duplicate key; each key may appear once");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        completed();
        break;
      case E::value: completed(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  void completed() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string pointer() const {
    std::string p;
    for (const Frame& f : frames_) p += "/" + (f.array ? std::to_string(f.index) : pointerToken(f.key));
    return p;
  }
  const Context& ctx_;
  std::vector<Frame> frames_;
};

int lineOf(const std::string& text, size_t byte, int* column) {
  int line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  *column = col;
  return line;
}

}  // namespace

const char* toString(FieldLocation v) { return nameOf(v, kLocations); }
const char* toString(Projection v) { return nameOf(v, kProjections); }
const char* toString(OpticalModel v) { return nameOf(v, kModels); }
const char* toString(Glow v) { return nameOf(v, kGlows); }
const char* toString(BackgroundType v) { return nameOf(v, kBackgrounds); }
const char* toString(SamplePoint v) { return nameOf(v, kSamples); }
const char* toString(ImageOrigin v) { return nameOf(v, kOrigins); }
const char* toString(Handedness v) { return nameOf(v, kHandedness); }

Spec parseSpec(const json& doc, const fs::path& baseDir, const std::string& sourceName) {
  const Context ctx{sourceName, fs::absolute(baseDir)};
  SpecObject o(ctx, doc, "",
               {"spec_version", "description", "dataset", "transfer_function", "background", "lighting", "objects",
                "view", "optical_model", "image", "renderer", "limits"});
  Spec s;
  s.source = sourceName;
  const json& version = o.require("spec_version", "spec_version " + std::to_string(kSpecVersion));
  if (!version.is_number() || version != kSpecVersion)
    fail(ctx, o.at("spec_version"), "unsupported spec_version " + version.dump() + "; this vkvr reads spec_version " +
                                        std::to_string(kSpecVersion));
  s.spec_version = kSpecVersion;
  if (const json* v = o.get("description")) s.description = readString(ctx, *v, o.at("description"));
  s.dataset = readDataset(ctx, o.require("dataset", "an object with \"grids\""), o.at("dataset"));
  s.transfer_function =
      readTransferFunction(ctx, o.require("transfer_function", "an object with \"points\""), o.at("transfer_function"));
  if (const json* v = o.get("background")) s.background = readBackground(ctx, *v, o.at("background"));
  if (const json* v = o.get("lighting")) s.lighting = readLighting(ctx, *v, o.at("lighting"));
  if (const json* v = o.get("objects")) s.objects = readObjects(ctx, *v, o.at("objects"));
  if (const json* v = o.get("view")) s.view = readView(ctx, *v, o.at("view"));
  if (const json* v = o.get("optical_model")) s.optical_model = readOpticalModel(ctx, *v, o.at("optical_model"));
  // Limits first: the image size is checked against them.
  if (const json* v = o.get("limits")) s.limits = readLimits(ctx, *v, o.at("limits"));
  s.image = readImage(ctx, o.get("image") ? *o.get("image") : json::object(), o.at("image"), s.limits);
  if (const json* v = o.get("renderer")) s.renderer = readRenderer(ctx, *v, o.at("renderer"));
  o.finish();
  return s;
}

void checkSpecFiles(const Spec& spec) {
  const std::string source = spec.source.string();
  auto check = [&](const fs::path& p, const std::string& pointer, const char* what) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      throw InputError(source, pointer, std::string(what) + " not found: " + p.string());
  };
  for (size_t k = 0; k < spec.dataset.grids.size(); ++k) {
    const GridSpec& g = spec.dataset.grids[k];
    const std::string at = "/dataset/grids/" + std::to_string(k);
    check(g.path, at + "/path", "data file");
    if (g.format == "plot3d") check(g.solution_path, at + "/solution", "PLOT3D solution file");
  }
  for (size_t k = 0; k < spec.objects.size(); ++k)
    check(spec.objects[k].path, "/objects/" + std::to_string(k) + "/path", "object file");
}

Spec loadSpec(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the spec file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const Context ctx{file.string(), fs::absolute(file).parent_path()};
  json doc;
  try {
    doc = json::parse(text, DuplicateKeyCheck(ctx));
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the last character read; report line:column.
    int column = 0;
    const int line = lineOf(text, e.byte > 0 ? e.byte - 1 : 0, &column);
    std::string what = e.what();
    if (auto pos = what.find(": "); what.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
      what = what.substr(pos + 2);
    throw InputError(file.string(), "line " + std::to_string(line) + ", column " + std::to_string(column),
                     "invalid JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number too large for a double (e.g. 1e400): nlohmann names the literal
    // but not its place; the literal's first occurrence is a good pointer.
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    std::string where;
    if (open != std::string::npos && close > open)
      if (size_t at = text.find(what.substr(open + 1, close - open - 1)); at != std::string::npos) {
        int column = 0;
        const int line = lineOf(text, at, &column);
        where = "line " + std::to_string(line) + ", column " + std::to_string(column);
      }
    throw InputError(file.string(), where, "invalid JSON: " + what.substr(what.find(']') + 2) +
                                               "; expected a finite number");
  }
  Spec spec = parseSpec(doc, ctx.baseDir, ctx.source);
  checkSpecFiles(spec);
  return spec;
}

json toJson(const Spec& s) {
  json grids = json::array();
  for (const auto& g : s.dataset.grids) grids.push_back(gridJson(g));
  json points = json::array();
  for (const auto& p : s.transfer_function.points)
    points.push_back({{"s", p.s}, {"color", vec3Json(p.color)}, {"extinction", p.extinction}});
  json background = {{"type", toString(s.background.type)}, {"color", vec3Json(s.background.color)}};
  if (s.background.type == BackgroundType::Checkerboard) {
    background["color2"] = vec3Json(s.background.color2);
    background["square_size"] = s.background.square_size;
  }
  json lights = json::array();
  for (const auto& l : s.lighting.lights)
    lights.push_back({{"type", l.type},
                      {l.type == "directional" ? "direction" : "position", vec3Json(l.position_or_direction)},
                      {"color", vec3Json(l.color)}});
  json objects = json::array();
  for (const auto& o : s.objects)
    objects.push_back({{"type", o.type}, {"path", pathString(o.path)}, {"color", vec3Json(o.color)}});
  const ViewSpec& v = s.view;
  return {
      {"spec_version", s.spec_version},
      {"description", s.description},
      {"dataset",
       {{"grids", grids},
        {"coordinate_system", s.dataset.coordinate_system},
        {"handedness", toString(s.dataset.handedness)},
        {"precision", s.dataset.precision}}},
      {"transfer_function", {{"color_model", s.transfer_function.color_model}, {"points", points}}},
      {"background", background},
      {"lighting", {{"model", s.lighting.model}, {"ambient", vec3Json(s.lighting.ambient)}, {"lights", lights}}},
      {"objects", objects},
      {"view",
       {{"projection", toString(v.projection)},
        {"eye", vec3Json(v.eye)},
        {"look_at", vec3Json(v.look_at)},
        {"up", vec3Json(v.up)},
        {"window", {{"left", v.left}, {"right", v.right}, {"bottom", v.bottom}, {"top", v.top}}},
        {"view_plane_distance", v.view_plane_distance},
        {"near", v.near},
        {"far", v.far},
        {"handedness", toString(v.handedness)}}},
      {"optical_model", {{"model", toString(s.optical_model.model)}, {"glow", toString(s.optical_model.glow)}}},
      {"image",
       {{"width", s.image.width},
        {"height", s.image.height},
        {"sample", toString(s.image.sample)},
        {"origin", toString(s.image.origin)},
        {"samples_per_pixel", s.image.samples_per_pixel},
        {"format", s.image.format},
        {"pixel_type", s.image.pixel_type}}},
      {"renderer", {{"method", s.renderer.method}, {"approximations", json(s.renderer.approximations)}}},
      {"limits", {{"max_pixels", s.limits.max_pixels}, {"max_cells", s.limits.max_cells}}},
  };
}

std::string toJsonString(const Spec& spec) { return toJson(spec).dump(); }

}  // namespace vkvr
