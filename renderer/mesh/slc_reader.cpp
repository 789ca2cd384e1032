// SLC reader: the volume format of VTK's vtkSLCReader (VTK's test data
// neghip.slc). An ASCII header
//   11111                                  magic
//   nx ny nz bits                          samples per axis, bits per sample (8)
//   sx sy sz                               spacing
//   unit_type data_origin data_modification data_compression (0 raw, 1 RLE)
//   icon_width icon_height X               then 3 icon planes of w x h bytes
// then nz slices of nx x ny bytes, x fastest: raw, or each "size X" and
// `size` bytes of run-length code, where a byte c gives a count c & 0x7f
// (0 ends the slice) of the c & 0x80 ? literal bytes that follow : copies of
// the next byte. The origin is 0; the axes those of the file.
#include <algorithm>
#include <string>
#include <vector>

#include "mesh/readers.h"
#include "mesh/scanner.h"
#include "util/error.h"

namespace vkvr {
namespace {

// After a count, the 'X' that marks the start of binary data (blanks before it allowed).
void expectX(Scanner& s, const std::string& what) {
  s.atEnd();
  const size_t at = s.pos();
  if (s.remaining() == 0 || *s.bytes(1, what) != 'X') s.fail(at, "expected 'X' before " + what);
}

// One run-length encoded slice into out (exactly out.size() bytes).
void decodeSlice(const Scanner& s, const char* code, size_t size, size_t offset, int slice, uint8_t* out,
                 size_t plane) {
  size_t in = 0, produced = 0;
  const std::string which = "slice " + std::to_string(slice) + ": ";
  while (in < size) {
    const auto c = uint8_t(code[in++]);
    const size_t count = c & 0x7f;
    if (count == 0) break;
    if (produced + count > plane)
      s.fail(offset + in - 1, which + "a run of " + std::to_string(count) + " runs past the slice's " +
                                  std::to_string(plane) + " samples");
    if (c & 0x80) {
      if (count > size - in) s.fail(offset + in - 1, which + "literal run past the slice's compressed size");
      std::copy_n(reinterpret_cast<const uint8_t*>(code + in), count, out + produced);
      in += count;
    } else {
      if (in >= size) s.fail(offset + in - 1, which + "run without its value");
      std::fill_n(out + produced, count, uint8_t(code[in++]));
    }
    produced += count;
  }
  if (produced != plane)
    s.fail(offset, which + "decodes to " + std::to_string(produced) + " samples, expected " + std::to_string(plane));
}

}  // namespace

RegularGrid readSlc(const std::filesystem::path& file) {
  Scanner s(file);
  auto integer = [&](const char* what, int64_t min, int64_t max) {
    s.atEnd();
    const size_t at = s.pos();
    const int64_t v = s.integer(what);
    if (v < min || v > max)
      s.fail(at, std::string(what) + " " + std::to_string(v) + " is out of range [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
    return v;
  };
  s.atEnd();
  if (s.integer("the SLC magic number 11111") != 11111) s.failAtLine(0, "not an SLC file: expected the magic 11111");
  RegularGrid grid;
  for (size_t a = 0; a < 3; ++a) grid.dims[a] = int(integer("dimension", 1, INT32_MAX));
  s.atEnd();
  const size_t dimsAt = s.pos();
  if (const int64_t bits = integer("bits per voxel", 0, INT32_MAX); bits != 8)
    s.fail(dimsAt, "bits per voxel " + std::to_string(bits) + ": SLC files hold 8-bit samples");
  checkDimensions(grid.dims, s.name(), s.place(dimsAt));
  glm::dvec3 spacing;
  s.atEnd();
  const size_t spacingAt = s.pos();
  for (int a = 0; a < 3; ++a) spacing[a] = s.number("spacing");
  const std::string spacingWhere = s.place(spacingAt);  // a line number, before the binary part
  integer("unit type", INT32_MIN, INT32_MAX);
  integer("data origin", INT32_MIN, INT32_MAX);
  integer("data modification", INT32_MIN, INT32_MAX);
  s.atEnd();
  const size_t compressionAt = s.pos();
  const int64_t compression = integer("data compression", INT32_MIN, INT32_MAX);
  if (compression != 0 && compression != 1)
    s.fail(compressionAt, "data compression " + std::to_string(compression) + " (0 raw or 1 run-length expected)");
  const int64_t iconWidth = integer("icon width", 0, 1 << 16), iconHeight = integer("icon height", 0, 1 << 16);
  expectX(s, "the icon");
  s.useByteOffsets();
  s.bytes(size_t(3 * iconWidth * iconHeight), "the icon (3 planes of icon width x height bytes)");

  const auto plane = size_t(grid.dims[0]) * size_t(grid.dims[1]);
  // A raw sample takes a byte; run-length code at least 2 bytes per 127 samples.
  if (uint64_t(grid.pointCount()) > (compression == 0 ? 1 : 64) * uint64_t(s.remaining()))
    s.failAtLine(dimsAt, std::to_string(grid.pointCount()) + " samples are more than the " +
                             std::to_string(s.remaining()) + " bytes after the header can hold");
  setEquallySpaced(grid, glm::dmat3(glm::dvec3(spacing.x, 0, 0), glm::dvec3(0, spacing.y, 0),
                                    glm::dvec3(0, 0, spacing.z)),
                   glm::dvec3(0.0), s.name(), spacingWhere);
  std::vector<uint8_t> bytes(size_t(grid.pointCount()));
  for (int z = 0; z < grid.dims[2]; ++z) {
    uint8_t* slice = bytes.data() + size_t(z) * plane;
    if (compression == 0) {
      const char* raw = s.bytes(plane, "slice " + std::to_string(z));
      std::copy_n(reinterpret_cast<const uint8_t*>(raw), plane, slice);
      continue;
    }
    const auto size = size_t(integer("compressed slice size", 0, INT32_MAX));
    expectX(s, "slice " + std::to_string(z));
    const size_t at = s.pos();
    decodeSlice(s, s.bytes(size, "compressed slice " + std::to_string(z)), size, at, z, slice, plane);
  }
  grid.fields.push_back(MeshField{"scalar", FieldLocation::Vertex, 1, std::vector<double>(bytes.begin(), bytes.end()),
                                  "uint8"});
  grid.sampleType = "uint8";
  if (!s.atEnd()) grid.diagnostics.notes.push_back("SLC: " + std::to_string(s.remaining()) + " bytes after the data ignored");
  validateGrid(grid, s.name());
  return grid;
}

}  // namespace vkvr
