// The generation specification: defaults, resolution, round trip, transform
// convention, every documented error, and the schema agreeing with the parser.
#include "spec/spec.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "util/error.h"

namespace vkvr {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const fs::path kBase = "/data/specs";  // need not exist: parseSpec does not touch files
const std::string kSource = "test.json";

// A valid spec using every section.
json fullDoc() {
  return json::parse(R"({
    "spec_version": 1,
    "description": "all sections",
    "dataset": {
      "grids": [
        {"path": "mesh.vtk", "format": "vtk", "field": "s", "location": "vertex", "time_step": 0,
         "transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
         "symmetry": [{"mirror": "x", "offset": 0.0}], "derived": null},
        {"path": "grid.xyz", "solution": "grid.q", "format": "plot3d", "derived": "pressure",
         "reader_options": {"iblank": "auto"}, "nonfinite": "zero"}
      ],
      "coordinate_system": "cartesian", "handedness": "right", "precision": "float64"
    },
    "transfer_function": {"color_model": "rgb", "points": [
      {"s": 0.0, "color": [0.9, 0.2, 0.1], "extinction": 0.3},
      {"s": 0.5, "color": [0.1, 0.9, 0.2], "extinction": 0.5},
      {"s": 0.5, "color": [0.2, 0.1, 0.9], "extinction": 1.0},
      {"s": 1.0, "color": [1, 1, 1], "extinction": 2.0}]},
    "background": {"type": "solid", "color": [0, 0, 0]},
    "lighting": {"model": "none"},
    "objects": [],
    "view": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
             "window": {"left": -1, "right": 1, "bottom": -1, "top": 1}, "view_plane_distance": 1.0,
             "near": 0.01, "far": 100.0, "handedness": "right"},
    "optical_model": {"model": "absorption_emission", "glow": "williams_max"},
    "image": {"width": 64, "height": 32, "sample": "center", "origin": "top_left",
              "samples_per_pixel": 1, "format": "exr"},
    "renderer": {"method": "exact", "approximations": {}},
    "limits": {"max_pixels": 1000000, "max_cells": 1000}
  })");
}

json minimalDoc() {
  return json::parse(R"({"spec_version": 1,
    "dataset": {"grids": [{"path": "m.vtk", "format": "vtk", "field": "s"}]},
    "transfer_function": {"points": [{"s": 0, "color": [1, 1, 1], "extinction": 1}]}})");
}

Spec parse(const json& doc) { return parseSpec(doc, kBase, kSource); }

// ---- defaults and resolution ---------------------------------------------

// The defaults as specs/README.md states them (literals, not the struct's own).
TEST(Spec, DefaultsAreTheDocumentedOnes) {
  const Spec s = parse(minimalDoc());
  const GridSpec& g = s.dataset.grids.at(0);
  EXPECT_EQ(g.location, FieldLocation::Vertex);
  EXPECT_EQ(g.time_step, 0);
  EXPECT_EQ(g.transform, glm::dmat4(1.0));
  EXPECT_TRUE(g.symmetry.empty());
  EXPECT_FALSE(g.derived.has_value());
  EXPECT_EQ(g.interpolation, "linear");
  EXPECT_TRUE(g.reader_options.empty());
  EXPECT_EQ(g.nonfinite, "error");
  EXPECT_TRUE(g.solution_path.empty());
  EXPECT_EQ(s.dataset.coordinate_system, "cartesian");
  EXPECT_EQ(s.dataset.handedness, Handedness::Right);
  EXPECT_EQ(s.dataset.precision, "float64");
  EXPECT_EQ(s.transfer_function.color_model, "rgb");
  EXPECT_EQ(s.background.type, BackgroundType::Solid);
  EXPECT_EQ(s.background.color, glm::dvec3(0, 0, 0));
  EXPECT_EQ(s.lighting.model, "none");
  EXPECT_TRUE(s.lighting.lights.empty());
  EXPECT_TRUE(s.objects.empty());
  EXPECT_EQ(s.view.projection, Projection::Orthographic);
  EXPECT_EQ(s.view.eye, glm::dvec3(0, 0, 5));
  EXPECT_EQ(s.view.look_at, glm::dvec3(0, 0, 0));
  EXPECT_EQ(s.view.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.view.left, -1);
  EXPECT_EQ(s.view.right, 1);
  EXPECT_EQ(s.view.bottom, -1);
  EXPECT_EQ(s.view.top, 1);
  EXPECT_EQ(s.view.view_plane_distance, 1.0);
  EXPECT_EQ(s.view.near, 0.01);
  EXPECT_EQ(s.view.far, 100.0);
  EXPECT_EQ(s.view.handedness, Handedness::Right);
  EXPECT_EQ(s.optical_model.model, OpticalModel::AbsorptionEmission);
  EXPECT_EQ(s.optical_model.glow, Glow::WilliamsMax);
  EXPECT_EQ(s.image.width, 512);
  EXPECT_EQ(s.image.height, 512);
  EXPECT_EQ(s.image.sample, SamplePoint::Center);
  EXPECT_EQ(s.image.origin, ImageOrigin::TopLeft);
  EXPECT_EQ(s.image.samples_per_pixel, 1);
  EXPECT_EQ(s.image.format, "exr");
  EXPECT_EQ(s.image.pixel_type, "float32");
  EXPECT_EQ(s.renderer.method, "exact");
  EXPECT_TRUE(s.renderer.approximations.empty());
  EXPECT_EQ(s.limits.max_pixels, 67108864);
  EXPECT_EQ(s.limits.max_cells, 50000000);
  EXPECT_EQ(s.source, kSource);
}

// Every key the schema documents appears, explicit, in the resolved spec.
TEST(Spec, ResolvedSpecStatesEveryDefault) {
  const json r = toJson(parse(minimalDoc()));
  EXPECT_EQ(r["view"]["window"], json::parse(R"({"left": -1.0, "right": 1.0, "bottom": -1.0, "top": 1.0})"));
  EXPECT_EQ(r["image"]["width"], 512);
  EXPECT_EQ(r["optical_model"]["glow"], "williams_max");
  EXPECT_EQ(r["dataset"]["grids"][0]["transform"],
            json::parse("[1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0]"));
  EXPECT_TRUE(r["dataset"]["grids"][0]["derived"].is_null());
  EXPECT_FALSE(r["dataset"]["grids"][0].contains("solution"));  // plot3d only
  EXPECT_EQ(r["limits"]["max_pixels"], 67108864);
  EXPECT_EQ(r["background"], json::parse(R"({"type": "solid", "color": [0.0, 0.0, 0.0]})"));
}

TEST(Spec, PathsResolveAgainstTheSpecFolderAndComeOutAbsolute) {
  json doc = minimalDoc();
  doc["dataset"]["grids"][0]["path"] = "../data/./spx/spx.vtk";
  doc["dataset"]["grids"].push_back(json::parse(R"({"path": "/abs/x.vtu", "format": "vtu", "field": "f"})"));
  const Spec s = parse(doc);
  EXPECT_EQ(s.dataset.grids[0].path, fs::path("/data/data/spx/spx.vtk"));
  EXPECT_EQ(s.dataset.grids[1].path, fs::path("/abs/x.vtu"));
  EXPECT_EQ(toJson(s)["dataset"]["grids"][0]["path"], "/data/data/spx/spx.vtk");
}

TEST(Spec, DerivedQuantityNamesTheField) {
  const Spec s = parse(fullDoc());
  const GridSpec& g = s.dataset.grids[1];
  EXPECT_EQ(g.format, "plot3d");
  EXPECT_EQ(g.solution_path, fs::path("/data/specs/grid.q"));
  ASSERT_TRUE(g.derived.has_value());
  EXPECT_EQ(*g.derived, "pressure");
  EXPECT_EQ(g.field, "pressure");
  EXPECT_EQ(g.reader_options.at("iblank"), "auto");
  EXPECT_EQ(g.nonfinite, "zero");
}

TEST(Spec, TwoEqualConsecutiveSIsADiscontinuity) {
  const Spec s = parse(fullDoc());
  ASSERT_EQ(s.transfer_function.points.size(), 4u);
  EXPECT_EQ(s.transfer_function.points[1].s, s.transfer_function.points[2].s);
  EXPECT_EQ(s.transfer_function.points[1].extinction, 0.5);
  EXPECT_EQ(s.transfer_function.points[2].extinction, 1.0);
}

TEST(Spec, IntegralFloatsAreIntegers) {
  json doc = minimalDoc();
  doc["image"] = json::parse(R"({"width": 256.0, "height": 128})");
  const Spec s = parse(doc);
  EXPECT_EQ(s.image.width, 256);
  EXPECT_EQ(s.image.height, 128);
}

TEST(Spec, OrthographicMayHaveANonPositiveNearPlane) {
  json doc = minimalDoc();
  doc["view"] = json::parse(R"({"near": -2, "far": 3})");
  EXPECT_EQ(parse(doc).view.near, -2);
}

// ---- transform convention --------------------------------------------------

// JSON is row-major (the matrix as written on paper); glm is column-major.
// A translation (tx, ty, tz) sits in the last column of the written matrix.
TEST(Spec, TransformIsRowMajorInJson) {
  json doc = minimalDoc();
  // Rotation by +90 degrees about z, scale 2, then translation (10, 20, 30).
  doc["dataset"]["grids"][0]["transform"] = json::parse(R"([0,-2,0,10, 2,0,0,20, 0,0,2,30, 0,0,0,1])");
  const glm::dmat4 m = parse(doc).dataset.grids[0].transform;
  EXPECT_EQ(m * glm::dvec4(1, 0, 0, 1), glm::dvec4(10, 22, 30, 1));  // x axis -> 2y
  EXPECT_EQ(m * glm::dvec4(0, 1, 0, 1), glm::dvec4(8, 20, 30, 1));   // y axis -> -2x
  EXPECT_EQ(m * glm::dvec4(0, 0, 1, 1), glm::dvec4(10, 20, 32, 1));
  EXPECT_EQ(m * glm::dvec4(0, 0, 0, 1), glm::dvec4(10, 20, 30, 1));
  // glm's element [column][row]:
  EXPECT_EQ(m[3][0], 10);
  EXPECT_EQ(m[1][0], -2);
  EXPECT_EQ(m[0][1], 2);
}

TEST(Spec, TransformWritesBackRowMajor) {
  json doc = minimalDoc();
  const json t = json::parse(R"([1,2,3,4, 5,6,7,8, 9,10,12,12, 0,0,0,1])");
  doc["dataset"]["grids"][0]["transform"] = t;
  const json out = toJson(parse(doc))["dataset"]["grids"][0]["transform"];
  for (size_t k = 0; k < 16; ++k) EXPECT_EQ(out[k].get<double>(), t[k].get<double>()) << k;
}

// ---- round trip -------------------------------------------------------------

Spec everythingNonDefault() {
  json doc = fullDoc();
  doc["dataset"]["grids"][0]["location"] = "cell";
  // Left-handed data, each grid taken into the right-handed world by a mirroring transform.
  doc["dataset"]["grids"][0]["transform"] = json::parse("[0.5,0,0,1.25, 0,0.25,0,-3, 0,0,-2,0.1, 0,0,0,1]");
  doc["dataset"]["grids"][1]["transform"] = json::parse("[1,0,0,0, 0,1,0,0, 0,0,-1,0, 0,0,0,1]");
  doc["dataset"]["grids"][0]["symmetry"] = json::parse(R"([{"mirror": "y", "offset": 1.5}, {"mirror": "z"}])");
  doc["dataset"]["handedness"] = "left";
  doc["dataset"]["precision"] = "float32";
  doc["background"] = json::parse(R"({"type": "checkerboard", "color": [0.1, 0.2, 0.3],
                                      "color2": [0.7, 0.8, 0.9], "square_size": 8})");
  doc["lighting"] = json::parse(R"({"model": "phong", "ambient": [0.1, 0.1, 0.1], "lights": [
      {"type": "directional", "direction": [0, 0, -1], "color": [1, 0.5, 0.25]},
      {"type": "point", "position": [1, 2, 3]}, {"type": "headlight", "color": [0.5, 0.5, 0.5]}],
      "material": {"ambient": 0.25, "diffuse": 0.75, "specular": 0.5, "specular_power": 12},
      "two_sided": false, "normal": "gradient", "gradient_floor": 0.125})");
  // Cell data have no gradient: that grid is not shaded.
  doc["dataset"]["grids"][0]["shaded"] = false;
  doc["objects"] = json::parse(R"([
      {"type": "opaque_mesh", "path": "fin.off", "format": "off", "color": [0.5, 0.5, 0.5],
       "transform": [2,0,0,1, 0,2,0,0, 0,0,2,0, 0,0,0,1], "normals": "vertex", "shaded": false},
      {"type": "isosurface", "grid": 1, "field": "density", "value": 0.75, "opacity": 0.5, "color": [1, 0, 0]},
      {"type": "isosurface", "value": 80, "grid": {"path": "neghip.slc", "format": "slc", "field": "scalars",
       "interpolation": "trilinear"}},
      {"type": "isosurface", "value": 0.5, "grid": {"path": "grid.xyz", "solution": "grid.q", "format": "plot3d",
       "field": "density"}}])");
  doc["view"] = json::parse(R"({"projection": "perspective", "eye": [1.1, 2.2, 3.3], "look_at": [0.1, 0.2, 0.3],
      "up": [0, 0, 1], "window": {"left": -0.3, "right": 0.7, "bottom": -0.2, "top": 0.4},
      "view_plane_distance": 0.75, "near": 0.5, "far": 12.5, "handedness": "left"})");
  doc["optical_model"] = json::parse(R"({"model": "emission_only", "glow": "wilhelms_van_gelder"})");
  doc["image"] = json::parse(R"({"width": 300, "height": 200, "origin": "bottom_left",
      "samples_per_pixel": 4, "format": "exr", "pixel_type": "float32"})");
  doc["renderer"] = json::parse(R"({"method": "pt", "approximations": {"sort": "centroid", "integration": "psi:64"}})");
  doc["limits"] = json::parse(R"({"max_pixels": 123456, "max_cells": 999})");
  return parse(doc);
}

TEST(Spec, RoundTripKeepsEveryField) {
  const Spec s = everythingNonDefault();
  // The parse really saw the non-defaults (so the round trip is not vacuous).
  EXPECT_EQ(s.background.square_size, 8);
  EXPECT_EQ(s.lighting.lights.size(), 3u);
  EXPECT_EQ(s.lighting.material.specular_power, 12);
  EXPECT_FALSE(s.lighting.two_sided);
  EXPECT_FALSE(s.dataset.grids[0].shaded);
  EXPECT_EQ(s.objects.at(0).normals, "vertex");
  EXPECT_EQ(s.objects.at(1).grid, 1);
  EXPECT_EQ(s.objects.at(2).source->format, "slc");
  EXPECT_EQ(s.objects.at(2).field, "scalars");
  EXPECT_EQ(s.dataset.grids[0].symmetry.at(1).axis, 2);
  EXPECT_EQ(s.view.handedness, Handedness::Left);
  EXPECT_EQ(s.renderer.approximations.at("integration"), "psi:64");

  const Spec back = parseSpec(toJson(s), "/elsewhere", kSource);  // paths are absolute: base unused
  EXPECT_EQ(back, s);
  // Through text too: numbers survive printing exactly.
  const Spec fromText = parseSpec(json::parse(toJsonString(s)), "/elsewhere", kSource);
  EXPECT_EQ(fromText, s);
  EXPECT_EQ(toJsonString(fromText), toJsonString(s));
}

TEST(Spec, RoundTripOfDefaults) {
  const Spec s = parse(minimalDoc());
  EXPECT_EQ(parseSpec(toJson(s), "/", kSource), s);
}

TEST(Spec, EnumSpellings) {
  EXPECT_STREQ(toString(Projection::Perspective), "perspective");
  EXPECT_STREQ(toString(ImageOrigin::BottomLeft), "bottom_left");
  EXPECT_STREQ(toString(Glow::WilhelmsVanGelder), "wilhelms_van_gelder");
  EXPECT_STREQ(toString(OpticalModel::AbsorptionOnly), "absorption_only");
  EXPECT_STREQ(toString(BackgroundType::Checkerboard), "checkerboard");
  EXPECT_STREQ(toString(SamplePoint::Corner), "corner");
  EXPECT_STREQ(toString(FieldLocation::Cell), "cell");
  EXPECT_STREQ(toString(Handedness::Left), "left");
}

// ---- every documented error -------------------------------------------------

struct ErrorCase {
  const char* name;
  const char* patch;      // RFC 6902 JSON patch applied to fullDoc()
  const char* pointer;    // expected InputError::where()
  const char* fragment;   // expected in InputError::detail()
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

const ErrorCase kErrors[] = {
    // unknown keys, at every level
    {"UnknownTopLevelKey", R"([{"op":"add","path":"/colour","value":1}])", "/colour",
     "unknown key; expected one of spec_version, description, dataset"},
    {"UnknownViewKey", R"([{"op":"add","path":"/view/upp","value":[0,1,0]}])", "/view/upp",
     "unknown key; expected one of projection, eye, look_at, up, window"},
    {"UnknownGridKey", R"([{"op":"add","path":"/dataset/grids/0/feild","value":"s"}])", "/dataset/grids/0/feild",
     "unknown key"},
    {"UnknownPointKey", R"([{"op":"add","path":"/transfer_function/points/1/alpha","value":1}])",
     "/transfer_function/points/1/alpha", "unknown key; expected one of s, color, extinction"},
    {"UnknownWindowKey", R"([{"op":"add","path":"/view/window/width","value":2}])", "/view/window/width",
     "expected one of left, right, bottom, top"},
    {"UnknownMirrorKey", R"([{"op":"add","path":"/dataset/grids/0/symmetry/0/plane","value":0}])",
     "/dataset/grids/0/symmetry/0/plane", "unknown key"},
    {"UnknownKeyIsEscaped", R"([{"op":"add","path":"/view/a~1b","value":0}])", "/view/a~1b", "unknown key"},
    {"UnknownLimitsKey", R"([{"op":"add","path":"/limits/max_memory","value":0}])", "/limits/max_memory",
     "expected one of max_pixels, max_cells"},
    // wrong types
    {"TopLevelNotObject", R"([{"op":"replace","path":"","value":[1]}])", "/", "expected an object"},
    {"SectionNotObject", R"([{"op":"replace","path":"/view","value":"front"}])", "/view",
     "expected an object with keys projection"},
    {"EyeNotArray", R"([{"op":"replace","path":"/view/eye","value":"abc"}])", "/view/eye",
     "expected an array of 3 numbers, got a value of type string"},
    {"EyeTwoNumbers", R"([{"op":"replace","path":"/view/eye","value":[1,2]}])", "/view/eye",
     "expected an array of 3 numbers, got an array of 2"},
    {"EyeElementString", R"([{"op":"replace","path":"/view/eye/1","value":"2"}])", "/view/eye/1",
     "expected a number, got a value of type string"},
    {"NumberIsBoolean", R"([{"op":"replace","path":"/view/near","value":true}])", "/view/near",
     "expected a number, got a value of type boolean"},
    {"WidthString", R"([{"op":"replace","path":"/image/width","value":"512"}])", "/image/width",
     "expected an integer"},
    {"WidthFraction", R"([{"op":"replace","path":"/image/width","value":512.5}])", "/image/width",
     "expected an integer, got 512.5"},
    {"FieldNotString", R"([{"op":"replace","path":"/dataset/grids/0/field","value":3}])", "/dataset/grids/0/field",
     "expected a string"},
    {"GridsNotArray", R"([{"op":"replace","path":"/dataset/grids","value":{}}])", "/dataset/grids",
     "expected an array"},
    {"DescriptionNotString", R"([{"op":"replace","path":"/description","value":1}])", "/description",
     "expected a string"},
    {"ReaderOptionNotString", R"([{"op":"replace","path":"/dataset/grids/1/reader_options/iblank","value":1}])",
     "/dataset/grids/1/reader_options/iblank", "expected a string value"},
    {"ApproximationNotString", R"([{"op":"add","path":"/renderer/approximations/sort","value":3}])",
     "/renderer/approximations/sort", "expected a string value"},
    {"ObjectsNotArray", R"([{"op":"replace","path":"/objects","value":{}}])", "/objects", "expected an array"},
    // unknown enumeration values, listing the valid ones
    {"Projection", R"([{"op":"replace","path":"/view/projection","value":"fisheye"}])", "/view/projection",
     "unknown value \"fisheye\"; expected one of orthographic, perspective"},
    {"OpticalModel", R"([{"op":"replace","path":"/optical_model/model","value":"scattering"}])",
     "/optical_model/model", "expected one of absorption_emission, emission_only, absorption_only"},
    {"Glow", R"([{"op":"replace","path":"/optical_model/glow","value":"max"}])", "/optical_model/glow",
     "expected one of williams_max, wilhelms_van_gelder"},
    {"BackgroundType", R"([{"op":"replace","path":"/background/type","value":"image"}])", "/background/type",
     "expected one of solid, checkerboard"},
    {"Sample", R"([{"op":"replace","path":"/image/sample","value":"random"}])", "/image/sample",
     "expected one of center, corner"},
    {"Origin", R"([{"op":"replace","path":"/image/origin","value":"top_right"}])", "/image/origin",
     "expected one of top_left, bottom_left"},
    {"Location", R"([{"op":"replace","path":"/dataset/grids/0/location","value":"face"}])",
     "/dataset/grids/0/location", "expected one of vertex, cell"},
    {"ViewHandedness", R"([{"op":"replace","path":"/view/handedness","value":"up"}])", "/view/handedness",
     "expected one of right, left"},
    {"Format", R"([{"op":"replace","path":"/dataset/grids/0/format","value":"stl"}])", "/dataset/grids/0/format",
     "expected one of vtk, vtu, vti, vtr, nrrd, nifti, slc, off, ucd, plot3d"},
    {"Nonfinite", R"([{"op":"replace","path":"/dataset/grids/1/nonfinite","value":"drop"}])",
     "/dataset/grids/1/nonfinite", "expected one of error, zero"},
    {"Interpolation", R"([{"op":"add","path":"/dataset/grids/0/interpolation","value":"cubic"}])",
     "/dataset/grids/0/interpolation", "expected one of linear, trilinear"},
    {"TrilinearNeedsALattice", R"([{"op":"add","path":"/dataset/grids/1/interpolation","value":"trilinear"}])",
     "/dataset/grids/1/interpolation", "format \"plot3d\" holds unstructured or curvilinear cells"},
    {"Method", R"([{"op":"replace","path":"/renderer/method","value":"splatting"}])", "/renderer/method",
     "expected one of exact, pt, raymarch"},
    {"CoordinateSystem", R"([{"op":"replace","path":"/dataset/coordinate_system","value":"cylindrical"}])",
     "/dataset/coordinate_system", "expected one of cartesian"},
    {"Precision", R"([{"op":"replace","path":"/dataset/precision","value":"float16"}])", "/dataset/precision",
     "expected one of float32, float64"},
    {"ColorModel", R"([{"op":"replace","path":"/transfer_function/color_model","value":"hsv"}])",
     "/transfer_function/color_model", "expected one of rgb"},
    {"LightingModel", R"([{"op":"replace","path":"/lighting/model","value":"gouraud"}])", "/lighting/model",
     "expected one of none, lambert, phong, blinn_phong"},
    {"ObjectType", R"([{"op":"add","path":"/objects/0","value":{"type":"cylinder","path":"a.off"}}])",
     "/objects/0/type", "expected one of opaque_mesh, isosurface"},
    {"Mirror", R"([{"op":"replace","path":"/dataset/grids/0/symmetry/0/mirror","value":"w"}])",
     "/dataset/grids/0/symmetry/0/mirror", "expected one of x, y, z"},
    {"ImageFormat", R"([{"op":"replace","path":"/image/format","value":"png"}])", "/image/format",
     "expected one of exr"},
    {"PixelType", R"([{"op":"add","path":"/image/pixel_type","value":"uint8"}])", "/image/pixel_type",
     "expected one of float32"},
    {"LightType", R"([{"op":"add","path":"/lighting/lights","value":[{"type":"spot","position":[0,0,0]}]}])",
     "/lighting/lights/0/type", "expected one of directional, point, headlight"},
    // the transfer-function table
    {"UnsortedTable", R"([{"op":"replace","path":"/transfer_function/points/2/s","value":0.25}])",
     "/transfer_function/points/2/s", "s must be non-decreasing, got 0.25 after 0.5"},
    {"ThreeEqualS", R"([{"op":"replace","path":"/transfer_function/points/3/s","value":0.5}])",
     "/transfer_function/points/3/s", "at most two consecutive entries may share s"},
    {"NegativeExtinction", R"([{"op":"replace","path":"/transfer_function/points/0/extinction","value":-0.1}])",
     "/transfer_function/points/0/extinction", "expected an extinction coefficient >= 0, got -0.1"},
    {"NegativeColor", R"([{"op":"replace","path":"/transfer_function/points/1/color/2","value":-1}])",
     "/transfer_function/points/1/color/2", "expected a colour component >= 0"},
    {"EmptyTable", R"([{"op":"replace","path":"/transfer_function/points","value":[]}])",
     "/transfer_function/points", "expected at least one"},
    {"PointWithoutExtinction", R"([{"op":"remove","path":"/transfer_function/points/0/extinction"}])",
     "/transfer_function/points/0/extinction", "missing"},
    // the view
    {"EmptyWindowX", R"([{"op":"replace","path":"/view/window/left","value":1}])", "/view/window",
     "empty window: expected left < right, got left = 1, right = 1"},
    {"EmptyWindowY", R"([{"op":"replace","path":"/view/window/bottom","value":2}])", "/view/window",
     "empty window: expected bottom < top"},
    {"UpParallel", R"([{"op":"replace","path":"/view/up","value":[0,0,2]}])", "/view/up",
     "up is parallel to the view direction"},
    {"UpAntiParallel", R"([{"op":"replace","path":"/view/up","value":[0,0,-1]}])", "/view/up",
     "up is parallel to the view direction"},
    {"UpZero", R"([{"op":"replace","path":"/view/up","value":[0,0,0]}])", "/view/up", "non-zero up"},
    {"EyeIsLookAt", R"([{"op":"replace","path":"/view/look_at","value":[0,0,5]}])", "/view/look_at",
     "equals eye"},
    {"PerspectiveNearZero",
     R"([{"op":"replace","path":"/view/projection","value":"perspective"},{"op":"replace","path":"/view/near","value":0}])",
     "/view/near", "expected near > 0 for a perspective projection"},
    {"NearNotBeforeFar", R"([{"op":"replace","path":"/view/far","value":0.01}])", "/view/far",
     "expected far > near"},
    {"ViewPlaneDistanceZero", R"([{"op":"replace","path":"/view/view_plane_distance","value":0}])",
     "/view/view_plane_distance", "expected a distance > 0"},
    // the image and the limits
    {"WidthZero", R"([{"op":"replace","path":"/image/width","value":0}])", "/image/width",
     "expected an integer >= 1, got 0"},
    {"HeightNegative", R"([{"op":"replace","path":"/image/height","value":-3}])", "/image/height",
     "expected an integer >= 1, got -3"},
    {"SamplesPerPixelZero", R"([{"op":"replace","path":"/image/samples_per_pixel","value":0}])",
     "/image/samples_per_pixel", "expected an integer >= 1"},
    {"ImageOverLimit", R"([{"op":"replace","path":"/limits/max_pixels","value":2047}])", "/image",
     "image of 64 x 32 = 2048 pixels exceeds limits.max_pixels = 2047"},
    {"MaxPixelsZero", R"([{"op":"replace","path":"/limits/max_pixels","value":0}])", "/limits/max_pixels",
     "expected an integer >= 1"},
    {"MaxCellsNegative", R"([{"op":"replace","path":"/limits/max_cells","value":-1}])", "/limits/max_cells",
     "expected an integer >= 1"},
    // the grid
    {"TransformFifteenNumbers", R"([{"op":"remove","path":"/dataset/grids/0/transform/15"}])",
     "/dataset/grids/0/transform", "expected 16 finite numbers (a row-major 4x4 matrix), got an array of 15"},
    {"TransformNotArray", R"([{"op":"replace","path":"/dataset/grids/0/transform","value":"identity"}])",
     "/dataset/grids/0/transform", "expected 16 finite numbers"},
    {"TransformElementString", R"([{"op":"replace","path":"/dataset/grids/0/transform/3","value":"1"}])",
     "/dataset/grids/0/transform/3", "expected a number"},
    {"TransformProjective", R"([{"op":"replace","path":"/dataset/grids/0/transform/14","value":1}])",
     "/dataset/grids/0/transform", "expected an affine transform (last row 0 0 0 1)"},
    {"TransformSingular", R"([{"op":"replace","path":"/dataset/grids/0/transform/10","value":0}])",
     "/dataset/grids/0/transform", "expected an invertible transform"},
    {"TimeStepOther", R"([{"op":"replace","path":"/dataset/grids/0/time_step","value":3}])",
     "/dataset/grids/0/time_step", "expected 0: the supported formats hold a single time step, got 3"},
    {"TimeStepNegative", R"([{"op":"replace","path":"/dataset/grids/0/time_step","value":-1}])",
     "/dataset/grids/0/time_step", "expected an integer >= 0"},
    {"NoGrids", R"([{"op":"replace","path":"/dataset/grids","value":[]}])", "/dataset/grids",
     "expected at least one grid"},
    {"GridWithoutPath", R"([{"op":"remove","path":"/dataset/grids/0/path"}])", "/dataset/grids/0/path",
     "missing; expected the data file's path"},
    {"GridEmptyPath", R"([{"op":"replace","path":"/dataset/grids/0/path","value":""}])", "/dataset/grids/0/path",
     "expected a file path"},
    {"GridWithoutFormat", R"([{"op":"remove","path":"/dataset/grids/0/format"}])", "/dataset/grids/0/format",
     "missing; expected one of vtk"},
    {"GridWithoutField", R"([{"op":"remove","path":"/dataset/grids/0/field"}])", "/dataset/grids/0/field",
     "missing; expected the name of the scalar field"},
    {"FieldDisagreesWithDerived", R"([{"op":"add","path":"/dataset/grids/1/field","value":"density"}])",
     "/dataset/grids/1/field", "expected the derived quantity's name \"pressure\""},
    {"DerivedEmpty", R"([{"op":"replace","path":"/dataset/grids/1/derived","value":""}])",
     "/dataset/grids/1/derived", "expected null or the name of a derived quantity"},
    {"SolutionWithoutPlot3d", R"([{"op":"add","path":"/dataset/grids/0/solution","value":"q.bin"}])",
     "/dataset/grids/0/solution", "only with format \"plot3d\""},
    {"Plot3dWithoutSolution", R"([{"op":"remove","path":"/dataset/grids/1/solution"}])",
     "/dataset/grids/1/solution", "missing; expected the PLOT3D solution"},
    // background, lighting, objects
    {"SolidWithSecondColour", R"([{"op":"add","path":"/background/color2","value":[1,1,1]}])",
     "/background/color2", "only a \"checkerboard\" background"},
    {"CheckerSquareZero",
     R"([{"op":"replace","path":"/background","value":{"type":"checkerboard","square_size":0}}])",
     "/background/square_size", "expected a square size > 0"},
    {"DirectionalLightWithPosition",
     R"([{"op":"add","path":"/lighting/lights","value":[{"type":"directional","position":[0,0,0]}]}])",
     "/lighting/lights/0/position", "a directional light has a direction only"},
    {"ObjectWithoutPath", R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","format":"ply"}}])",
     "/objects/0/path", "missing"},
    {"ObjectWithoutFormat", R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a.ply"}}])",
     "/objects/0/format", "missing; expected one of off, ply, obj, stl"},
    {"MeshFormat", R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a","format":"vtk"}}])",
     "/objects/0/format", "expected one of off, ply, obj, stl"},
    {"MeshNormals",
     R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a","format":"off","normals":"smooth"}}])",
     "/objects/0/normals", "expected one of face, vertex"},
    {"MeshWithAnIsovalue",
     R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a","format":"off","value":1}}])",
     "/objects/0/value", "is an isosurface's key"},
    {"MeshOpacity",
     R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a","format":"off","opacity":0.5}}])",
     "/objects/0/opacity", "and is opaque"},
    {"IsosurfaceWithAPath",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":0,"value":1,"path":"a.off"}}])",
     "/objects/0/path", "is an opaque_mesh's key"},
    {"IsosurfaceWithoutValue", R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":0}}])",
     "/objects/0/value", "missing; expected the isovalue"},
    {"IsosurfaceOfAMissingGrid", R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":2,"value":1}}])",
     "/objects/0/grid", "grid 2 does not exist; the dataset has 2 grid(s)"},
    {"IsosurfaceGridNotAnIndex", R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":"0","value":1}}])",
     "/objects/0/grid", "expected an integer"},
    {"IsosurfaceOfCellData",
     R"([{"op":"replace","path":"/dataset/grids/0/location","value":"cell"},
         {"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":0,"value":1}}])",
     "/objects/0/grid", "an isosurface needs vertex data"},
    {"IsosurfaceOpacityZero",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","grid":0,"value":1,"opacity":0}}])",
     "/objects/0/opacity", "expected an opacity in (0, 1]"},
    {"IsosurfaceOwnGridWithField",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","value":1,"field":"s",
         "grid":{"path":"b.vtk","format":"vtk","field":"s"}}}])",
     "/objects/0/field", "the isosurface's own grid names its field"},
    {"IsosurfaceOwnGridShaded",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","value":1,
         "grid":{"path":"b.vtk","format":"vtk","field":"s","shaded":false}}}])",
     "/objects/0/grid/shaded", "is not rendered as a volume"},
    {"IsosurfaceOwnGridMirrored",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","value":1,
         "grid":{"path":"b.vtk","format":"vtk","field":"s","symmetry":[{"mirror":"x"}]}}}])",
     "/objects/0/grid/symmetry", "takes no symmetry"},
    {"IsosurfaceOwnGridBad",
     R"([{"op":"add","path":"/objects/0","value":{"type":"isosurface","value":1,"grid":{"path":"b.vtk","format":"vtk"}}}])",
     "/objects/0/grid/field", "missing; expected the name of the scalar field"},
    // lighting
    {"HeadlightWithDirection",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight","direction":[0,0,1]}]}}])",
     "/lighting/lights/0/direction", "a headlight shines along the view direction"},
    {"LambertWithSpecular",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}],
         "material":{"specular":0.5}}}])",
     "/lighting/material/specular", "model \"lambert\" has no specular term"},
    {"SpecularPowerBelowOne",
     R"([{"op":"replace","path":"/lighting","value":{"model":"phong","lights":[{"type":"headlight"}],
         "material":{"specular_power":0.5}}}])",
     "/lighting/material/specular_power", "expected a specular power >= 1"},
    {"NegativeDiffuse",
     R"([{"op":"replace","path":"/lighting","value":{"model":"phong","lights":[{"type":"headlight"}],
         "material":{"diffuse":-1}}}])",
     "/lighting/material/diffuse", "expected a coefficient >= 0"},
    {"UnknownMaterialKey",
     R"([{"op":"replace","path":"/lighting","value":{"model":"phong","lights":[{"type":"headlight"}],
         "material":{"shininess":3}}}])",
     "/lighting/material/shininess", "unknown key; expected one of ambient, diffuse, specular, specular_power"},
    {"NegativeGradientFloor",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}],"gradient_floor":-1}}])",
     "/lighting/gradient_floor", "expected a gradient magnitude >= 0"},
    {"NormalKind",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}],"normal":"central"}}])",
     "/lighting/normal", "expected one of gradient"},
    {"TwoSidedNotBoolean",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}],"two_sided":1}}])",
     "/lighting/two_sided", "expected true or false"},
    {"LitModelWithNoLight", R"([{"op":"replace","path":"/lighting","value":{"model":"phong"}}])", "/lighting",
     "with no lights and no ambient light shades everything black"},
    // what no renderer would read: refused, never ignored (docs/reliability.md)
    {"ApproximationsWithMethodExact", R"([{"op":"add","path":"/renderer/approximations/sort","value":"centroid"}])",
     "/renderer/approximations",
     "approximations apply to method pt or raymarch, and this spec's method is exact; set the method to pt or "
     "raymarch, or remove"},
    {"ApproximationsWithTheDefaultMethod",
     R"([{"op":"replace","path":"/renderer","value":{"approximations":{"integration":"gouraud"}}}])",
     "/renderer/approximations", "this spec's method is exact (the default); set the method to pt"},
    {"LightsWithoutALightingModel",
     R"([{"op":"add","path":"/lighting/lights","value":[{"type":"point","position":[0,0,0]}]}])",
     "/lighting/lights", "has no effect with model \"none\""},
    {"AmbientWithoutALightingModel", R"([{"op":"add","path":"/lighting/ambient","value":[0.2,0.2,0.2]}])",
     "/lighting/ambient", "has no effect with model \"none\""},
    {"MaterialWithoutALightingModel", R"([{"op":"add","path":"/lighting/material","value":{"diffuse":0.5}}])",
     "/lighting/material", "has no effect with model \"none\""},
    {"TwoSidedWithoutALightingModel", R"([{"op":"add","path":"/lighting/two_sided","value":false}])",
     "/lighting/two_sided", "has no effect with model \"none\""},
    {"GradientFloorWithoutALightingModel", R"([{"op":"add","path":"/lighting/gradient_floor","value":0.1}])",
     "/lighting/gradient_floor", "has no effect with model \"none\""},
    {"GridShadedWithoutALightingModel", R"([{"op":"add","path":"/dataset/grids/1/shaded","value":false}])",
     "/dataset/grids/1/shaded", "has no effect with lighting model \"none\""},
    {"ObjectShadedWithoutALightingModel",
     R"([{"op":"add","path":"/objects/0","value":{"type":"opaque_mesh","path":"a","format":"off","shaded":true}}])",
     "/objects/0/shaded", "has no effect with lighting model \"none\""},
    {"LightingThatShadesNothing",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}]}},
         {"op":"add","path":"/dataset/grids/0/shaded","value":false},
         {"op":"add","path":"/dataset/grids/1/shaded","value":false}])",
     "/lighting/model", "\"lambert\" shades nothing: every grid and object is \"shaded\": false"},
    {"LightingOfAnAbsorptionOnlyVolume",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}]}},
         {"op":"replace","path":"/optical_model/model","value":"absorption_only"}])",
     "/lighting/model", "or emits nothing (absorption_only)"},
    {"ShadedCellData",
     R"([{"op":"replace","path":"/lighting","value":{"model":"lambert","lights":[{"type":"headlight"}]}},
         {"op":"replace","path":"/dataset/grids/0/location","value":"cell"}])",
     "/dataset/grids/0/location", "set \"shaded\": false on the grid, or use vertex data"},
    {"CornerSampleWithSupersampling",
     R"([{"op":"replace","path":"/image/sample","value":"corner"},{"op":"replace","path":"/image/samples_per_pixel","value":2}])",
     "/image/sample", "has no effect with samples_per_pixel 2"},
    {"ReaderOptionsOfAFormatWithout", R"([{"op":"add","path":"/dataset/grids/0/reader_options","value":{"iblank":"no"}}])",
     "/dataset/grids/0/reader_options", "the vtk reader takes no options"},
    {"ViewPlaneDistanceOrthographic", R"([{"op":"replace","path":"/view/view_plane_distance","value":2}])",
     "/view/view_plane_distance", "has no effect on an orthographic projection"},
    {"LeftHandedDataNotConverted", R"([{"op":"replace","path":"/dataset/handedness","value":"left"}])",
     "/dataset/handedness", "grid 0's transform keeps the handedness, so its image would be mirrored"},
    // the version
    {"UnsupportedVersion", R"([{"op":"replace","path":"/spec_version","value":2}])", "/spec_version",
     "unsupported spec_version 2; this vkvr reads spec_version 1"},
    {"VersionString", R"([{"op":"replace","path":"/spec_version","value":"1"}])", "/spec_version",
     "unsupported spec_version \"1\""},
    {"MissingVersion", R"([{"op":"remove","path":"/spec_version"}])", "/spec_version", "missing"},
    {"MissingDataset", R"([{"op":"remove","path":"/dataset"}])", "/dataset", "missing"},
    {"MissingTransferFunction", R"([{"op":"remove","path":"/transfer_function"}])", "/transfer_function",
     "missing"},
};

class SpecError : public testing::TestWithParam<ErrorCase> {};

TEST_P(SpecError, NamesTheFileThePathAndWhatWasExpected) {
  const ErrorCase& c = GetParam();
  const json doc = fullDoc().patch(json::parse(c.patch));
  try {
    parse(doc);
    FAIL() << "accepted: " << doc.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kSource);
    EXPECT_EQ(e.where(), c.pointer) << e.what();
    EXPECT_NE(e.detail().find(c.fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::string(kSource) + ": " + c.pointer), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Spec, SpecError, testing::ValuesIn(kErrors),
                         [](const testing::TestParamInfo<ErrorCase>& i) { return std::string(i.param.name); });

TEST(SpecError, TheBaseDocumentIsValid) { EXPECT_NO_THROW(parse(fullDoc())); }

// Non-finite numbers cannot be written in JSON text, but a document built in
// code can hold them; every number is checked.
TEST(SpecError, NonFiniteNumbersAnywhere) {
  for (const char* p : {"/view/eye/0", "/view/window/top", "/view/near", "/transfer_function/points/1/s",
                        "/transfer_function/points/2/extinction", "/dataset/grids/0/transform/5",
                        "/dataset/grids/0/symmetry/0/offset", "/background/color/1"}) {
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
      json doc = fullDoc();
      doc[json::json_pointer(p)] = bad;
      try {
        parse(doc);
        ADD_FAILURE() << p << " accepted " << bad;
      } catch (const InputError& e) {
        EXPECT_EQ(e.where(), p);
        EXPECT_NE(e.detail().find("finite number"), std::string::npos) << e.what();
      }
    }
  }
}

// ---- files ---------------------------------------------------------------------

class SpecFiles : public testing::Test {
 protected:
  void SetUp() override {
    // Unique per process too: several build folders may run their tests at once.
    dir_ = fs::temp_directory_path() / ("vkvr_spec_test_" + std::to_string(getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "data");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(SpecFiles, LoadResolvesAgainstTheSpecFileFolder) {
  write("data/m.vtk", "x");
  json doc = minimalDoc();
  doc["dataset"]["grids"][0]["path"] = "data/m.vtk";
  const fs::path file = write("s.json", doc.dump());
  const Spec s = loadSpec(file);
  EXPECT_EQ(s.dataset.grids[0].path, (dir_ / "data/m.vtk").lexically_normal());
  EXPECT_EQ(s.source, file);
}

TEST_F(SpecFiles, MissingDataFileIsAnError) {
  json doc = fullDoc();
  doc["dataset"]["grids"][0]["path"] = "data/m.vtk";
  doc["dataset"]["grids"][1]["path"] = "data/g.xyz";
  doc["dataset"]["grids"][1]["solution"] = "data/g.q";
  write("data/m.vtk", "x");
  write("data/g.xyz", "x");
  const fs::path file = write("s.json", doc.dump());
  try {
    loadSpec(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.where(), "/dataset/grids/1/solution");
    EXPECT_NE(e.detail().find("PLOT3D solution file not found: " + (dir_ / "data/g.q").string()), std::string::npos)
        << e.what();
  }
  write("data/g.q", "x");
  EXPECT_NO_THROW(loadSpec(file));
  // parseSpec alone never looks at files; checkSpecFiles does.
  doc["objects"] = json::parse(R"([{"type": "opaque_mesh", "path": "data/none.off", "format": "off"}])");
  const Spec s = parseSpec(doc, dir_, "x.json");
  try {
    checkSpecFiles(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/objects/0/path");
    EXPECT_NE(e.detail().find("object file not found"), std::string::npos);
  }
}

TEST_F(SpecFiles, SyntaxErrorsGiveLineAndColumn) {
  // The "2" on line 3 is at column 7.
  const fs::path file = write("bad.json", "{\n  \"spec_version\": 1,\n  \"b\" 2}\n");
  try {
    loadSpec(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.where(), "line 3, column 7");
    EXPECT_NE(e.detail().find("invalid JSON: syntax error"), std::string::npos) << e.what();
    EXPECT_EQ(e.detail().find("json.exception"), std::string::npos) << e.what();
  }
}

TEST_F(SpecFiles, DuplicateKeysAreRefusedWithTheirPath) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {R"({"spec_version": 1, "view": {"near": 1, "far": 5, "near": 2}})", "/view/near"},
           {R"({"a": [{"s": 0}, {"s": 1, "s": 2}]})", "/a/1/s"},
           {R"({"a": [[1, 2], {"x": {"y": 0}, "z": [3], "z": 4}]})", "/a/1/z"},
           {R"({"spec_version": 1, "spec_version": 1})", "/spec_version"}}) {
    const fs::path file = write("d.json", text);
    try {
      loadSpec(file);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(e.detail().find("duplicate key"), std::string::npos) << e.what();
    }
  }
}

TEST_F(SpecFiles, TruncatedAndEmptyFiles) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"", "line 1, column 1"}, {"{\n  \"spec_version\": 1,\n", "line 3, column 1"}}) {
    const fs::path file = write("t.json", text);
    try {
      loadSpec(file);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(e.detail().find("unexpected end of input"), std::string::npos) << e.what();
    }
  }
}

TEST_F(SpecFiles, NumberOverflowIsLocated) {
  const fs::path file = write("o.json", "{\"spec_version\": 1,\n \"view\": {\"near\": 1e400}}");
  try {
    loadSpec(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 2, column 19") << e.what();
    EXPECT_NE(e.detail().find("1e400"), std::string::npos) << e.what();
  }
}

TEST_F(SpecFiles, UnreadableFile) {
  try {
    loadSpec(dir_ / "absent.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "absent.json").string());
    EXPECT_NE(e.detail().find("cannot open"), std::string::npos);
  }
}

// ---- the schema agrees with the parser ----------------------------------------

const json& schema() {
  static const json s = [] {
    std::ifstream in(fs::path(VKVR_SOURCE_DIR) / "specs/schema.json");
    return json::parse(in);  // throws (fails the test) if it is not valid JSON
  }();
  return s;
}

const json& deref(const json& node) {
  if (node.contains("$ref")) {
    const std::string ref = node["$ref"];
    return schema()[json::json_pointer(ref.substr(1))];  // "#/$defs/x" -> "/$defs/x"
  }
  return node;
}

// Collects, for every object schema reached, the keys the resolved spec used
// there; arrays are walked through "items".
void collectKeys(const json& value, const json& node, const std::string& where,
                 std::map<std::string, std::pair<std::set<std::string>, std::set<std::string>>>& seen) {
  const json& s = deref(node);
  // A key that holds one of several kinds (an isosurface's grid: an index or a grid object).
  if (value.is_object() && s.contains("oneOf") && !s.contains("properties")) {
    for (const json& branch : s["oneOf"])
      if (deref(branch).contains("properties")) return collectKeys(value, branch, where, seen);
  }
  // Maps of free-form keys (reader_options, approximations) have no property list.
  if (value.is_object() && !s.contains("properties") && s.value("additionalProperties", json(true)).is_object())
    return;
  if (value.is_object()) {
    ASSERT_TRUE(s.contains("properties")) << where;
    auto& entry = seen[where];
    for (auto it = s["properties"].begin(); it != s["properties"].end(); ++it) entry.first.insert(it.key());
    // A reference that forbids some of the referred schema's keys here (an isosurface's grid: no "shaded").
    if (node.contains("not") && node["not"].contains("required"))
      for (const auto& k : node["not"]["required"]) entry.first.erase(k.get<std::string>());
    for (auto it = value.begin(); it != value.end(); ++it) {
      entry.second.insert(it.key());
      ASSERT_TRUE(s["properties"].contains(it.key())) << where << "/" << it.key() << " is not in the schema";
      collectKeys(*it, s["properties"][it.key()], where + "/" + it.key(), seen);
    }
  } else if (value.is_array() && s.contains("items")) {
    for (const auto& v : value) collectKeys(v, s["items"], where + "/*", seen);
  }
}

TEST(SpecSchema, IsDraft202012AndListsTheParsersKeys) {
  EXPECT_EQ(schema()["$schema"], "https://json-schema.org/draft/2020-12/schema");
  // The union of two resolved specs that between them use every optional key.
  std::map<std::string, std::pair<std::set<std::string>, std::set<std::string>>> seen;
  collectKeys(toJson(everythingNonDefault()), schema(), "", seen);
  collectKeys(toJson(parse(fullDoc())), schema(), "", seen);
  ASSERT_TRUE(seen.count(""));
  EXPECT_EQ(seen[""].first.size(), 12u);
  for (const auto& [where, keys] : seen) EXPECT_EQ(keys.first, keys.second) << "at " << (where.empty() ? "/" : where);
  // Required keys in the schema are the ones whose absence the parser refuses.
  EXPECT_EQ(schema()["required"], json::parse(R"(["spec_version", "dataset", "transfer_function"])"));
}

// The parser rejects what the schema does not list (unknown keys) and accepts
// what it does: every schema property of every section is accepted above via
// the round trip; here, each section refuses a key the schema lacks.
TEST(SpecSchema, ParserRefusesKeysOutsideTheSchema) {
  for (const char* section : {"/dataset", "/transfer_function", "/background", "/lighting", "/view",
                              "/optical_model", "/image", "/renderer", "/limits", "/dataset/grids/0"}) {
    json doc = fullDoc();
    doc[json::json_pointer(section)]["not_in_schema"] = 1;
    EXPECT_THROW(parse(doc), InputError) << section;
  }
}

// ---- the example specs ------------------------------------------------------

TEST(SpecExamples, EveryExampleParsesAndItsDataExist) {
  const fs::path specs = fs::path(VKVR_SOURCE_DIR) / "specs";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(specs)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "schema.json") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    std::ifstream in(entry.path());
    const Spec s = parseSpec(json::parse(in), specs, entry.path().string());
    // 256² throughout, but for a peer's scene kept at its own size (its baselines are 300²).
    EXPECT_EQ(s.image.width, entry.path().filename() == "vtk_projected_tetrahedra.json" ? 300 : 256);
    EXPECT_FALSE(s.description.empty());
    bool present = true;
    for (const auto& g : s.dataset.grids) present = present && fs::exists(g.path);
    if (present)
      EXPECT_NO_THROW(checkSpecFiles(s));
    else
      std::cout << "[ SKIPPED  ] data of " << entry.path().filename() << " not present\n";
  }
  EXPECT_GE(n, 6);
}

// Each example frames its data: the bounding box and scalar range stated in the
// data's PROVENANCE.md project inside the window, lie in [near, far], and fall
// within the transfer function's table; pixels are square.
TEST(SpecExamples, ViewsFrameTheDataAndTablesCoverTheRange) {
  struct Expected {
    const char* spec;
    glm::dvec3 lo, hi;
    double sMin, sMax;
  };
  const Expected examples[] = {
      {"spx.json", {-2.96967, -3.47329, -4.6975}, {2.96967, 3.47329, 4.6975}, 0.0, 2.254},
      {"bluntfin.json", {-7.81575, 0, 0}, {14.3622, 8.32756, 5.72425}, 0.1926, 4.9775},
      {"combustor.json", {0, -5.66214, 23.3312}, {16.51, 5.66214, 36.195}, 0.197813, 0.710419},
      {"loxpost.json", {-14.9868, -14.9967, 0}, {15, 14.9967, 4.82053}, 0.0, 1.39144},
      {"post.json", {-2.83993, -2.85685, 0}, {2.8625, 2.85685, 1.12555}, 0.355368, 1.64124},
      {"torus.json", {-3.6, -3.58028, -0.99452}, {3.6, 3.58028, 0.99452}, -12.7313, 13.0111},
  };
  const fs::path specs = fs::path(VKVR_SOURCE_DIR) / "specs";
  for (const Expected& x : examples) {
    SCOPED_TRACE(x.spec);
    std::ifstream in(specs / x.spec);
    const Spec s = parseSpec(json::parse(in), specs, x.spec);
    const ViewSpec& v = s.view;
    ASSERT_EQ(v.projection, Projection::Orthographic);
    const glm::dvec3 w = glm::normalize(v.eye - v.look_at);
    const glm::dvec3 u = glm::normalize(glm::cross(v.up, w));
    const glm::dvec3 vv = glm::cross(w, u);
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 p{k & 1 ? x.hi.x : x.lo.x, k & 2 ? x.hi.y : x.lo.y, k & 4 ? x.hi.z : x.lo.z};
      const glm::dvec3 q = p - v.eye;
      EXPECT_GT(glm::dot(q, u), v.left);
      EXPECT_LT(glm::dot(q, u), v.right);
      EXPECT_GT(glm::dot(q, vv), v.bottom);
      EXPECT_LT(glm::dot(q, vv), v.top);
      EXPECT_GT(glm::dot(q, -w), v.near);
      EXPECT_LT(glm::dot(q, -w), v.far);
    }
    EXPECT_DOUBLE_EQ((v.right - v.left) / s.image.width, (v.top - v.bottom) / s.image.height);
    const auto& pts = s.transfer_function.points;
    EXPECT_LE(pts.front().s, x.sMin);
    EXPECT_GE(pts.back().s, x.sMax);
    EXPECT_GE(pts.size(), 3u);
  }
}

// ---- the CLI ------------------------------------------------------------------

struct CliResult {
  int status;
  std::string output;
};

CliResult runCli(const std::string& args) {
  const std::string cmd = std::string(VKVR_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

TEST_F(SpecFiles, CliCheckReportsTheErrorAndExits2) {
  json doc = minimalDoc();
  doc["view"] = json::parse(R"({"upp": [0, 1, 0]})");
  const fs::path file = write("bad.json", doc.dump());
  const CliResult r = runCli("spec check " + file.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(file.string() + ": /view/upp: unknown key; expected one of projection"),
            std::string::npos)
      << r.output;
}

TEST_F(SpecFiles, CliCheckOkAndResolve) {
  write("m.vtk", "x");
  const fs::path file = write("good.json", minimalDoc().dump());
  const CliResult check = runCli("spec check " + file.string());
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_EQ(check.output, "ok\n");
  const CliResult resolve = runCli("spec resolve " + file.string());
  EXPECT_EQ(resolve.status, 0) << resolve.output;
  const json printed = json::parse(resolve.output);
  EXPECT_EQ(printed, toJson(loadSpec(file)));
  EXPECT_EQ(printed["dataset"]["grids"][0]["path"], (dir_ / "m.vtk").lexically_normal().generic_string());
  EXPECT_EQ(printed["image"]["samples_per_pixel"], 1);
}

TEST_F(SpecFiles, CliMissingFileExits2) {
  const CliResult r = runCli("spec resolve " + (dir_ / "absent.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vkvr
