// NIfTI-1 reader (the nifti1.h header layout of the NIfTI Data Format
// Working Group): a single-file .nii, or the same gzip-compressed (.nii.gz,
// told by its first bytes, not by its name). Placement by the standard's
// three methods: the sform where sform_code > 0, else the quaternion qform
// where qform_code > 0, else pixdim scaling (method 1, origin 0). Values
// scaled by scl_slope/scl_inter where the slope is finite and non-zero, as
// nifti1_io does.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/inflate.h"
#include "mesh/readers.h"
#include "mesh/sample_type.h"
#include "mesh/scanner.h"
#include "util/error.h"

namespace vkvr {
namespace {

constexpr size_t kHeaderSize = 348;

struct NiftiType {
  int code;
  const char* name;
  std::optional<SampleType> type;  // empty: a type vkvr does not read as a scalar
};
constexpr NiftiType kTypes[] = {
    {1, "BINARY", {}},         {2, "UINT8", SampleType::UInt8},     {4, "INT16", SampleType::Int16},
    {8, "INT32", SampleType::Int32}, {16, "FLOAT32", SampleType::Float32}, {32, "COMPLEX64", {}},
    {64, "FLOAT64", SampleType::Float64}, {128, "RGB24", {}},         {256, "INT8", SampleType::Int8},
    {512, "UINT16", SampleType::UInt16}, {768, "UINT32", SampleType::UInt32}, {1024, "INT64", SampleType::Int64},
    {1280, "UINT64", SampleType::UInt64}, {1536, "FLOAT128", {}},     {1792, "COMPLEX128", {}},
    {2048, "COMPLEX256", {}},  {2304, "RGBA32", {}},
};

const char* xformName(int code) {
  switch (code) {
    case 1: return "scanner";
    case 2: return "aligned";
    case 3: return "Talairach";
    case 4: return "MNI-152";
    case 5: return "template";
    default: return "unknown code";
  }
}

// xyzt_units' spatial part.
const char* spatialUnit(uint8_t xyztUnits) {
  switch (xyztUnits & 7) {
    case 1: return "metres";
    case 2: return "millimetres";
    case 3: return "micrometres";
    default: return "unstated units";
  }
}

// The NIfTI bytes, decompressed as far as they are needed.
class NiftiBytes {
 public:
  explicit NiftiBytes(const std::filesystem::path& file) : path_(file.string()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(path_, "", "cannot open file");
    std::ostringstream ss;
    ss << in.rdbuf();
    file_ = std::move(ss).str();
    gzip_ = file_.size() >= 2 && uint8_t(file_[0]) == 0x1f && uint8_t(file_[1]) == 0x8b;
    if (gzip_) inflater_.emplace(reinterpret_cast<const uint8_t*>(file_.data()), file_.size(), path_, 0);
  }

  bool gzip() const { return gzip_; }
  // The most bytes the file can hold (decompressed).
  uint64_t capacity() const { return gzip_ ? Inflater::maxInflated(file_.size()) : file_.size(); }
  // The first n bytes, or nullptr if the (decompressed) file is shorter.
  const uint8_t* first(size_t n) {
    if (!gzip_) return n <= file_.size() ? reinterpret_cast<const uint8_t*>(file_.data()) : nullptr;
    if (data_.size() < n) {
      const size_t had = data_.size();
      data_.resize(n);
      data_.resize(had + inflater_->read(data_.data() + had, n - had));
    }
    return data_.size() >= n ? data_.data() : nullptr;
  }
  // What follows the first n bytes (checking a gzip stream to its end).
  uint64_t after(size_t n) { return gzip_ ? data_.size() - n + inflater_->skipToEnd() : file_.size() - n; }
  // "byte N (what)" in the decompressed stream.
  std::string at(size_t offset, const std::string& what) const {
    return "byte " + std::to_string(offset) + (gzip_ ? " of the decompressed data" : "") + " (" + what + ")";
  }
  [[noreturn]] void fail(size_t offset, const std::string& field, const std::string& what) const {
    throw InputError(path_, at(offset, field), what);
  }

 private:
  std::string path_, file_;
  bool gzip_ = false;
  std::optional<Inflater> inflater_;
  std::vector<uint8_t> data_;
};

}  // namespace

RegularGrid readNifti(const std::filesystem::path& file) {
  const std::string path = file.string();
  NiftiBytes bytes(file);
  const uint8_t* first = bytes.first(kHeaderSize);
  if (first == nullptr)
    throw InputError(path, bytes.at(0, "header"), "the file is shorter than the 348-byte NIfTI-1 header");
  std::array<uint8_t, kHeaderSize> header;  // a copy: decompressing further moves the bytes
  std::copy_n(first, kHeaderSize, header.begin());
  const uint8_t* h = header.data();
  // sizeof_hdr tells the byte order: 348 in the file's order.
  bool big = false;
  const int32_t le = loadValue<int32_t>(h, false), be = loadValue<int32_t>(h, true);
  if (le == 540 || be == 540) bytes.fail(0, "sizeof_hdr", "540: a NIfTI-2 file; vkvr reads NIfTI-1");
  if (le != 348 && be != 348)
    bytes.fail(0, "sizeof_hdr", "not a NIfTI-1 file: sizeof_hdr is " + std::to_string(le) +
                                    " (348 expected, in either byte order)");
  big = be == 348;
  auto i16 = [&](size_t off) { return int(loadValue<int16_t>(h + off, big)); };
  auto f32 = [&](size_t off) { return double(loadValue<float>(h + off, big)); };

  const std::string magic(reinterpret_cast<const char*>(h + 344), 4);
  if (magic == std::string("ni1\0", 4))
    bytes.fail(344, "magic", "'ni1': the header of a .hdr/.img pair; vkvr reads single-file NIfTI-1 (.nii, .nii.gz)");
  if (magic != std::string("n+1\0", 4))
    bytes.fail(344, "magic", "expected \"n+1\" (single-file NIfTI-1), found an Analyze or unknown header");

  // Dimensions: 3-D, or more with one volume.
  const int ndim = i16(40);
  if (ndim < 1 || ndim > 7) bytes.fail(40, "dim[0]", std::to_string(ndim) + " dimensions (1 to 7 expected)");
  if (ndim < 3) bytes.fail(40, "dim[0]", std::to_string(ndim) + "-D data: vkvr reads 3-D volumes");
  RegularGrid grid;
  for (int k = 1; k <= ndim; ++k) {
    const int n = i16(size_t(40 + 2 * k));
    const std::string name = "dim[" + std::to_string(k) + "]";
    if (n < 1) bytes.fail(size_t(40 + 2 * k), name, std::to_string(n) + " samples (at least 1 expected)");
    if (k <= 3) grid.dims[size_t(k - 1)] = n;
    else if (n > 1)
      bytes.fail(size_t(40 + 2 * k), name,
                 std::to_string(n) + (k == 4 ? " time points" : " samples along dimension " + std::to_string(k)) +
                     ": vkvr reads a single 3-D volume (" + std::to_string(ndim) + "-D data with " + name + " = " +
                     std::to_string(n) + " holds more)");
  }
  checkDimensions(grid.dims, path, bytes.at(42, "dim[1..3]"));

  const int code = i16(70);
  const NiftiType* type = nullptr;
  for (const NiftiType& t : kTypes)
    if (t.code == code) type = &t;
  if (type == nullptr) bytes.fail(70, "datatype", std::to_string(code) + " is not a NIfTI-1 datatype");
  if (!type->type)
    bytes.fail(70, "datatype", std::string(type->name) + " (" + std::to_string(code) +
                                   ") is not a scalar type vkvr reads (integers of 8 to 64 bits, FLOAT32, FLOAT64)");
  const SampleType sample = *type->type;
  const size_t size = sampleSize(sample);
  if (i16(72) != int(8 * size))
    bytes.fail(72, "bitpix", std::to_string(i16(72)) + " bits, but datatype " + type->name + " has " +
                                 std::to_string(8 * size));

  const double voxOffset = f32(108);
  if (!(voxOffset >= double(kHeaderSize + 4)) || voxOffset != std::floor(voxOffset) || voxOffset > 1e15)
    bytes.fail(108, "vox_offset", "expected a whole number of bytes >= 352, found " + shortNumber(voxOffset));
  const auto dataStart = size_t(voxOffset);
  const uint64_t count = uint64_t(grid.pointCount()), need = count * size;
  // Checked before anything is allocated for the samples.
  if (need > bytes.capacity() || dataStart > bytes.capacity() - need)
    bytes.fail(dataStart, "data", std::to_string(count) + " " + type->name + " samples from vox_offset " +
                                      std::to_string(dataStart) + " need " + std::to_string(dataStart + need) +
                                      " bytes, more than the file can hold (" +
                                      (bytes.gzip() ? "decompressed at most " : "") +
                                      std::to_string(bytes.capacity()) + " bytes)");

  // Placement.
  const int qformCode = i16(252), sformCode = i16(254);
  glm::dmat3 step(1.0);
  glm::dvec3 origin(0.0);
  std::string method;
  size_t placedBy = 280;
  auto pixdim = [&](int k) {
    const double d = f32(size_t(76 + 4 * k));
    if (!std::isfinite(d) || d <= 0)
      bytes.fail(size_t(76 + 4 * k), "pixdim[" + std::to_string(k) + "]",
                 "voxel size " + shortNumber(d) + " (a positive number expected)");
    return d;
  };
  if (sformCode > 0) {
    for (int r = 0; r < 3; ++r) {
      const size_t row = 280 + 16 * size_t(r);
      for (int a = 0; a < 3; ++a) step[a][r] = f32(row + 4 * size_t(a));
      origin[r] = f32(row + 12);
    }
    method = "sform (" + std::string(xformName(sformCode)) + ")";
  } else if (qformCode > 0) {
    // nifti1.h method 2: R from the unit quaternion (a, b, c, d), a = sqrt(1 - b^2 - c^2 - d^2);
    // the k axis flipped where qfac = pixdim[0] < 0.
    double b = f32(256), c = f32(260), d = f32(264), a = 1.0 - (b * b + c * c + d * d);
    if (a < 1e-7) {  // a 180-degree rotation: (b, c, d) renormalised, as nifti1_io does
      const double s = 1.0 / std::sqrt(b * b + c * c + d * d);
      b *= s, c *= s, d *= s, a = 0.0;
    } else {
      a = std::sqrt(a);
    }
    const glm::dmat3 rotation(glm::dvec3(a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c)),
                              glm::dvec3(2 * (b * c - a * d), a * a + c * c - b * b - d * d, 2 * (c * d + a * b)),
                              glm::dvec3(2 * (b * d + a * c), 2 * (c * d - a * b), a * a + d * d - c * c - b * b));
    const double qfac = f32(76) < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) step[k] = rotation[k] * pixdim(k + 1) * (k == 2 ? qfac : 1.0);
    origin = {f32(268), f32(272), f32(276)};
    method = "qform (" + std::string(xformName(qformCode)) + ")";
    placedBy = 256;
  } else {
    for (int k = 0; k < 3; ++k) step[k][k] = pixdim(k + 1);
    method = "pixdim scaling (no sform or qform; origin 0)";
    placedBy = 80;
  }
  setEquallySpaced(grid, step, origin, path, bytes.at(placedBy, method));

  const uint8_t* data = bytes.first(dataStart + size_t(need));
  if (data == nullptr)
    bytes.fail(dataStart, "data", "the file ends before the " + std::to_string(count) + " " + type->name +
                                      " samples (" + std::to_string(need) + " bytes from vox_offset " +
                                      std::to_string(dataStart) + ")");
  MeshField scalar{"scalar", FieldLocation::Vertex, 1, std::vector<double>(size_t(count)), sampleTypeName(sample)};
  loadSamples(sample, data + dataStart, size_t(count), big, scalar.values.data());
  const uint64_t extra = bytes.after(dataStart + size_t(need));

  const double slope = f32(112), inter = std::isfinite(f32(116)) ? f32(116) : 0.0;
  if (std::isfinite(slope) && slope != 0.0) {
    for (double& v : scalar.values) v = slope * v + inter;
    if (slope != 1.0 || inter != 0.0)
      grid.diagnostics.notes.push_back("NIfTI: values scaled by scl_slope " + shortNumber(slope) +
                                       ", scl_inter " + shortNumber(inter));
  }
  grid.fields.push_back(std::move(scalar));
  grid.sampleType = sampleTypeName(sample);
  grid.diagnostics.notes.push_back("NIfTI: placed by the " + method + ", coordinates in " +
                                   spatialUnit(h[123]));
  if (extra > 0) grid.diagnostics.notes.push_back("NIfTI: " + std::to_string(extra) + " bytes after the data ignored");
  validateGrid(grid, path);
  return grid;
}

}  // namespace vkvr
