// vkvr._core: the native half of the vkvr Python package (vkvr/__init__.py
// is the other): the generation spec, EXR I/O, rendering and the harness's
// comparison. Every call that renders, compares, reads or writes releases the
// GIL, and no call keeps state between calls, so calls may run from any
// number of threads at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstring>
#include <optional>

#include <nlohmann/json.hpp>

#include "comparison_run.h"
#include "gates.h"
#include "image/image.h"
#include "image_loading.h"
#include "render/render.h"
#include "spec/spec.h"
#include "util/error.h"

namespace py = pybind11;
using nlohmann::json;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// An InputError raised by the spec's reader: becomes vkvr.SpecError.
struct SpecFailure : vkvr::InputError {
  explicit SpecFailure(const vkvr::InputError& e) : InputError(e) {}
};

template <class F>
auto readingSpec(F&& read) {
  try {
    return read();
  } catch (const SpecFailure&) {
    throw;
  } catch (const vkvr::InputError& e) {
    throw SpecFailure(e);
  }
}

std::string pointerToken(const std::string& key) {
  std::string t;
  for (char c : key) t += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return t;
}

// A Python document (dict, list, str, int, float, bool, None, os.PathLike)
// as JSON; anything else is a SpecError at its JSON pointer.
json toJson(py::handle h, const std::string& pointer, const std::string& source) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h) || py::hasattr(h, "__index__"))  // numpy integers too
    return h.attr("__index__")().cast<int64_t>();
  if (py::isinstance<py::float_>(h) || py::hasattr(h, "__float__"))  // numpy floats too
    return h.attr("__float__")().cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::hasattr(h, "__fspath__")) return py::str(h.attr("__fspath__")()).cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    json out = json::object();
    for (const auto& [key, value] : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        throw SpecFailure(vkvr::InputError(source, pointer.empty() ? "/" : pointer, "expected string keys"));
      const std::string k = key.cast<std::string>();
      out[k] = toJson(value, pointer + "/" + pointerToken(k), source);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    json out = json::array();
    size_t i = 0;
    for (const py::handle item : h) out.push_back(toJson(item, pointer + "/" + std::to_string(i++), source));
    return out;
  }
  throw SpecFailure(vkvr::InputError(source, pointer.empty() ? "/" : pointer,
                                     "expected a JSON value, got a Python " +
                                         py::str(py::type::of(h).attr("__name__")).cast<std::string>()));
}

py::object toPython(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// An H x W x 4 float32 array of an image's planes.
py::array_t<float> stackPlanes(const std::array<const cv::Mat*, 4>& planes) {
  const int h = planes[0]->rows, w = planes[0]->cols;
  py::array_t<float> out({h, w, 4});
  auto px = out.mutable_unchecked<3>();
  for (int c = 0; c < 4; ++c)
    for (int y = 0; y < h; ++y) {
      const float* row = planes[size_t(c)]->ptr<float>(y);
      for (int x = 0; x < w; ++x) px(y, x, c) = row[x];
    }
  return out;
}

py::array_t<float> rgbaArray(const vkvr::ImageRGBA& image) {
  py::array_t<float> out({image.height, image.width, 4});
  std::memcpy(out.mutable_data(), image.rgba.data(), image.rgba.size() * sizeof(float));
  return out;
}

vkvr::ImageRGBA rgbaImage(const FloatArray& pixels, const std::string& name) {
  if (pixels.ndim() != 3 || pixels.shape(2) != 4 || pixels.shape(0) < 1 || pixels.shape(1) < 1)
    throw vkvr::InputError(name, "shape", "expected an H x W x 4 array");
  vkvr::ImageRGBA image(int(pixels.shape(1)), int(pixels.shape(0)));
  std::memcpy(image.rgba.data(), pixels.data(), image.rgba.size() * sizeof(float));
  return image;
}

// A comparison input made from pixels (the file loader's result, for arrays).
vkvr::harness::LoadedImage loadedFromPixels(const FloatArray& pixels, const std::string& name,
                                            const std::map<std::string, std::string>& attributes) {
  const vkvr::ImageRGBA image = rgbaImage(pixels, name);
  vkvr::harness::LoadedImage out;
  out.file = name;
  cv::Mat interleaved(image.height, image.width, CV_32FC4, const_cast<float*>(image.rgba.data()));
  cv::split(interleaved, out.planes);
  out.attributes = attributes;
  vkvr::harness::checkFinite(out);
  return out;
}

// One finished comparison: what `harness compare` computes for a pair.
class NativeComparison {
 public:
  explicit NativeComparison(vkvr::harness::ComparisonRun run) : run_(std::move(run)) {}

  std::string json() const { return run_.json.dump(); }

  py::array_t<float> image(const std::string& name) const {
    const auto& ch = run_.comparison.channels;
    const cv::Mat vkvr::harness::ChannelAnalysis::*member = name == "D"    ? &vkvr::harness::ChannelAnalysis::D
                                                            : name == "NF" ? &vkvr::harness::ChannelAnalysis::NF
                                                            : name == "X"  ? &vkvr::harness::ChannelAnalysis::X
                                                            : name == "SD" ? &vkvr::harness::ChannelAnalysis::SD
                                                                           : nullptr;
    if (!member) throw py::key_error("no image " + name + " (expected D, NF, X or SD)");
    return stackPlanes({&(ch[0].*member), &(ch[1].*member), &(ch[2].*member), &(ch[3].*member)});
  }

  py::array_t<bool> mask() const {
    const cv::Mat& m = run_.comparison.mask;
    py::array_t<bool> out({m.rows, m.cols});
    auto px = out.mutable_unchecked<2>();
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x) px(y, x) = m.at<uchar>(y, x) != 0;
    return out;
  }

  void report(const std::string& dir) const {
    py::gil_scoped_release release;
    vkvr::harness::writeRunReport(dir, run_);
  }

  std::vector<std::tuple<std::string, double, double, bool>> check(
      const std::vector<std::pair<std::string, double>>& limits) const {
    std::vector<vkvr::harness::Gate> gates;
    for (const auto& [key, limit] : limits) gates.push_back({key, limit});
    std::vector<std::tuple<std::string, double, double, bool>> out;
    for (const auto& g : vkvr::harness::evaluateGates(run_.json, gates))
      out.emplace_back(g.path, g.value, g.limit, g.exceeded);
    return out;
  }

 private:
  vkvr::harness::ComparisonRun run_;
};

void raise(const char* type, const vkvr::InputError& e) {
  const py::object cls = py::module_::import("vkvr._errors").attr(type);
  const py::object error = cls(e.what(), e.file(), e.where(), e.detail());
  PyErr_SetObject(cls.ptr(), error.ptr());
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "vkvr's native module; use the vkvr package, which wraps it.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SpecFailure& e) {
      raise("SpecError", e);
    } catch (const vkvr::InputError& e) {
      raise("InputError", e);
    }
  });

  py::class_<vkvr::Spec>(m, "Spec", R"(A generation specification: every parameter of a volume-rendered image
(specs/README.md), read, validated and resolved once. Errors are vkvr.SpecError
naming the file and the JSON pointer of the offending value.)")
      .def_static(
          "load",
          [](const std::filesystem::path& path) { return readingSpec([&] { return vkvr::loadSpec(path); }); },
          py::arg("path"),
          "Reads a spec file: validated (unknown keys are errors), defaults resolved, relative paths made "
          "absolute against its folder, referenced data files checked to exist.")
      .def_static(
          "from_dict",
          [](const py::dict& doc, const std::filesystem::path& baseDir, const std::string& source, bool checkFiles) {
            const json j = toJson(doc, "", source);
            return readingSpec([&] {
              vkvr::Spec spec = vkvr::parseSpec(j, baseDir, source);
              if (checkFiles) vkvr::checkSpecFiles(spec);
              return spec;
            });
          },
          py::arg("doc"), py::arg("base_dir") = ".", py::arg("source") = "<dict>", py::arg("check_files") = true,
          "A spec from a dict of the JSON format; relative paths resolve against base_dir; check_files=False "
          "accepts data files that do not exist here.")
      .def("to_dict", [](const vkvr::Spec& s) { return toPython(vkvr::toJson(s)); },
           "The resolved spec as a dict: every default explicit, paths absolute.")
      .def("to_json", [](const vkvr::Spec& s) { return vkvr::toJsonString(s); },
           "The resolved spec as compact JSON with a stable key order (what an image's vkvr.spec holds).")
      .def_property_readonly("source", [](const vkvr::Spec& s) { return s.source.string(); },
                             "The file (or name) the spec was read from.")
      .def_property_readonly("description", [](const vkvr::Spec& s) { return s.description; })
      .def_property_readonly("width", [](const vkvr::Spec& s) { return s.image.width; })
      .def_property_readonly("height", [](const vkvr::Spec& s) { return s.image.height; })
      .def_property_readonly("method", [](const vkvr::Spec& s) { return s.renderer.method; },
                             "renderer.method: the default method of vkvr.render.")
      .def_property_readonly("approximations", [](const vkvr::Spec& s) { return s.renderer.approximations; },
                             "renderer.approximations: the projected-tetrahedra settings, key -> value.")
      .def("__eq__", [](const vkvr::Spec& a, const vkvr::Spec& b) {
        return vkvr::toJsonString(a) == vkvr::toJsonString(b);
      })
      .def("__repr__", [](const vkvr::Spec& s) {
        return "<vkvr.Spec " + s.source.string() + ": " + std::to_string(s.image.width) + "x" +
               std::to_string(s.image.height) + ", " + s.renderer.method + ">";
      });

  m.def(
      "read_exr",
      [](const std::string& path) {
        vkvr::ImageFile file;
        {
          py::gil_scoped_release release;
          file = vkvr::readExr(path);
        }
        return std::make_pair(rgbaArray(file.image), file.attributes);
      },
      py::arg("path"));

  m.def(
      "write_exr",
      [](const std::string& path, const FloatArray& pixels, const std::map<std::string, std::string>& attributes) {
        const vkvr::ImageRGBA image = rgbaImage(pixels, path);
        py::gil_scoped_release release;
        vkvr::writeExr(path, image, attributes);
      },
      py::arg("path"), py::arg("pixels"), py::arg("attributes"));

  m.def(
      "render",
      [](const vkvr::Spec& spec, const std::string& method, const std::map<std::string, std::string>& approximations,
         std::optional<int> width, std::optional<int> height, const std::string& device, std::optional<int> threads,
         bool progress) {
        vkvr::RenderRequest request;
        request.method = method;
        request.approximations = approximations;
        request.names = {"method", "approx", "device", "threads"};
        request.width = width;
        request.height = height;
        request.device = device;
        request.threads = threads;
        request.progress = progress;
        vkvr::RenderResult result;
        std::map<std::string, std::string> attributes;
        {
          py::gil_scoped_release release;
          const vkvr::Spec resolved = vkvr::resolveRenderSpec(spec, request);
          result = vkvr::renderSpec(resolved, vkvr::loadVolumes(resolved), request);
          attributes = vkvr::renderAttributes(resolved, result);
        }
        return std::make_pair(rgbaArray(result.image), attributes);
      },
      py::arg("spec"), py::arg("method"), py::arg("approximations"), py::arg("width"), py::arg("height"),
      py::arg("device"), py::arg("threads"), py::arg("progress"));

  py::class_<vkvr::harness::LoadedImage>(m, "LoadedImage", "An image as the harness reads it (R, G, B, A planes).");
  m.def(
      "load_image",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return vkvr::harness::loadImage(path);
      },
      py::arg("path"));
  m.def("image_from_pixels", &loadedFromPixels, py::arg("pixels"), py::arg("name"), py::arg("attributes"));

  py::class_<NativeComparison>(m, "NativeComparison")
      .def("json", &NativeComparison::json)
      .def("image", &NativeComparison::image, py::arg("name"))
      .def("mask", &NativeComparison::mask)
      .def("report", &NativeComparison::report, py::arg("directory"))
      .def("check", &NativeComparison::check, py::arg("limits"));

  m.def(
      "compare",
      [](const vkvr::harness::LoadedImage& a, const vkvr::harness::LoadedImage& b, const vkvr::Spec* spec,
         const std::optional<std::string>& filters, const std::optional<std::vector<double>>& thresholds,
         int minBlobPixels, double backgroundTolerance) {
        vkvr::harness::CompareOptions options;
        if (filters) options.cascade = vkvr::harness::parseCascade(*filters);
        if (thresholds) options.thresholds = *thresholds;
        if (minBlobPixels < 1) throw vkvr::InputError("", "min_blob_pixels", "expected a positive number");
        if (!(backgroundTolerance >= 0)) throw vkvr::InputError("", "background_tolerance", "expected a number >= 0");
        options.minBlobPixels = minBlobPixels;
        options.backgroundTolerance = backgroundTolerance;
        py::gil_scoped_release release;
        std::optional<vkvr::harness::BenchmarkScene> scene;
        if (spec) scene = vkvr::harness::loadBenchmarkScene(*spec);
        return NativeComparison(vkvr::harness::runComparison(a, b, options, scene ? &*scene : nullptr));
      },
      py::arg("a"), py::arg("b"), py::arg("spec"), py::arg("filters"), py::arg("thresholds"),
      py::arg("min_blob_pixels"), py::arg("background_tolerance"));

  m.attr("CHANNELS") = py::make_tuple("R", "G", "B", "combined");
}
