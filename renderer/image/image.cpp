#include "image/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <string_view>
#include <vector>
#include <cmath>
#include <exception>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "util/atomic_file.h"
#include "util/error.h"

namespace vkvr {
namespace {

// One FrameBuffer slice per channel of the interleaved RGBA buffer. `base` is
// the address of pixel (0, 0) shifted by the data window origin, as OpenEXR
// addresses pixels by absolute data-window coordinates.
void addSlices(Imf::FrameBuffer& fb, char* base, const char* const* names, int count,
               size_t rowStride) {
  for (int c = 0; c < count; ++c)
    fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 4 * sizeof(float),
                                   rowStride, 1, 1, c == 3 ? 1.0 : 0.0));
}

const char* const kChannelNames[4] = {"R", "G", "B", "A"};

}  // namespace

void writeExr(const std::filesystem::path& file, const ImageRGBA& image,
              const std::map<std::string, std::string>& attributes) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
    throw InputError(file.string(), "", "image to write has inconsistent size " +
                                            std::to_string(image.width) + "x" +
                                            std::to_string(image.height));
  checkWritable(file);
  writeAtomically(file, [&](const std::filesystem::path& tmp) {
    try {
      // ZIP is lossless, so FLOAT pixels come back bit for bit.
      Imf::Header header(image.width, image.height, 1.0f, Imath::V2f(0, 0), 1.0f,
                         Imf::INCREASING_Y, Imf::ZIP_COMPRESSION);
      for (const char* name : kChannelNames) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      for (const auto& [key, value] : attributes) header.insert(key, Imf::StringAttribute(value));
      Imf::OutputFile out(tmp.c_str(), header);
      Imf::FrameBuffer fb;
      // The FrameBuffer API wants a mutable base pointer even for writing.
      char* base = reinterpret_cast<char*>(const_cast<float*>(image.rgba.data()));
      addSlices(fb, base, kChannelNames, 4, size_t(image.width) * 4 * sizeof(float));
      out.setFrameBuffer(fb);
      out.writePixels(image.height);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(file.string(), "", std::string("cannot write EXR: ") + e.what());
    }
  });
}

namespace {

// Bytes that OpenEXR 3.1 reads for an attribute of a fixed-size type. It reads
// exactly that many, whatever the attribute's size field says, and takes the
// bytes after them for the next attribute: a size that disagrees would make
// its walk and ours part ways (a 16-byte box2i claiming 80 bytes led it to
// take spec text for a string size and allocate 2 GB).
const std::map<std::string, uint32_t, std::less<>> kFixedAttributeSize = {
    {"box2f", 16},  {"box2i", 16},       {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
    {"double", 8},  {"envmap", 1},       {"float", 4},           {"int", 4},         {"keycode", 28},
    {"lineOrder", 1}, {"m33d", 72},      {"m33f", 36},           {"m44d", 128},      {"m44f", 64},
    {"rational", 8}, {"tiledesc", 9},    {"timecode", 8},        {"v2d", 16},        {"v2f", 8},
    {"v2i", 8},     {"v3d", 24},         {"v3f", 12},            {"v3i", 12}};

// The attributes every EXR header has (the file layout's "required
// attributes") with their types. OpenEXR fills a missing one with a default
// (a 64 x 64 window, ZIP), which the checks below would not have seen.
const std::pair<const char*, const char*> kRequiredAttributes[] = {
    {"channels", "chlist"},          {"compression", "compression"}, {"dataWindow", "box2i"},
    {"displayWindow", "box2i"},      {"lineOrder", "lineOrder"},     {"pixelAspectRatio", "float"},
    {"screenWindowCenter", "v2f"},   {"screenWindowWidth", "float"}};

// Walks the EXR header before OpenEXR does, and refuses everything vkvr does
// not read (tiled, deep, multi-part files; channels other than full-resolution
// HALF or FLOAT R, G, B, A) and everything that would make OpenEXR 3.1
// allocate more than the file holds: it allocates whatever size an attribute,
// a string in a string vector or a preview image claims, and sizes its line
// buffer from the data window, the channels and the compression's lines per
// chunk (4 channels x 4 bytes x 65536 x 256 lines = 256 MB at most here).
void checkExrHeader(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const uint64_t fileSize = std::filesystem::file_size(file);
  auto fail = [&](uint64_t at, const std::string& what) {
    throw InputError(file.string(), "byte " + std::to_string(at), what);
  };
  auto readLe32 = [&] {  // EXR is little-endian
    unsigned char b[4] = {0, 0, 0, 0};
    in.read(reinterpret_cast<char*>(b), 4);
    return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  };
  const uint32_t magic = readLe32(), version = readLe32();
  if (!in || magic != 20000630) fail(0, "not an OpenEXR file (magic number 20000630 expected)");
  constexpr uint32_t kLongNames = 0x400;
  if ((version & 0xff) != 2 || (version & ~(0xffu | kLongNames)) != 0)
    fail(4, "version field " + std::to_string(version) +
                ": only single-part scanline OpenEXR 2 files are read (tiled, deep and multi-part are not)");
  const size_t maxName = (version & kLongNames) ? 255 : 31;
  auto readName = [&](const char* what) {
    std::string name;
    for (char c; in.get(c) && c != '\0';)
      if (name.size() == maxName)
        fail(uint64_t(in.tellg()), std::string(what) + " longer than " + std::to_string(maxName) + " bytes");
      else name += c;
    if (!in) fail(fileSize, std::string("file ends inside an attribute ") + what);
    return name;
  };
  std::map<std::string, std::string> types;  // name -> type of every attribute seen
  int32_t yMin = 0, yMax = -1;
  int compression = -1;
  while (true) {
    const uint64_t at = uint64_t(in.tellg());
    const std::string name = readName("name");
    if (name.empty()) break;
    const std::string type = readName("type");
    const auto size = int32_t(readLe32());
    const uint64_t value = uint64_t(in.tellg());
    if (!in || size < 0 || uint64_t(size) > fileSize - value)
      fail(at, "attribute size " + std::to_string(size) + " runs past the end of the file (" +
                   std::to_string(fileSize) + " bytes)");
    const auto fixed = kFixedAttributeSize.find(type);
    if (fixed != kFixedAttributeSize.end() && uint32_t(size) != fixed->second)
      fail(at, "attribute '" + name + "' of type " + type + " has size " + std::to_string(size) +
                   " (" + std::to_string(fixed->second) + " expected)");
    std::string v(size_t(size), '\0');
    in.read(v.data(), size);
    auto le32 = [&](size_t p) {
      return uint32_t(uint8_t(v[p])) | uint32_t(uint8_t(v[p + 1])) << 8 | uint32_t(uint8_t(v[p + 2])) << 16 |
             uint32_t(uint8_t(v[p + 3])) << 24;
    };
    const std::string where = "attribute '" + name + "': ";
    if (name == "dataWindow" && type == "box2i") {
      const auto xMin = int32_t(le32(0)), xMax = int32_t(le32(8));
      yMin = int32_t(le32(4));
      yMax = int32_t(le32(12));
      // OpenEXR sizes its line buffers and offset table from the window
      // before reading any pixel: refuse absurd windows here.
      const int64_t w = int64_t(xMax) - xMin + 1, h = int64_t(yMax) - yMin + 1;
      if (w <= 0 || h <= 0 || w > (int64_t(1) << 16) || h > (int64_t(1) << 16))
        fail(value, "implausible dataWindow " + std::to_string(w) + "x" + std::to_string(h) +
                        " (1 to 65536 pixels each way expected)");
    } else if (name == "compression" && type == "compression") {
      compression = uint8_t(v[0]);
    } else if (type == "chlist") {
      // OpenEXR reads a channel list up to its terminating NUL, not up to
      // the attribute's size: the two must agree, or it reads on into the
      // next attribute and takes text for sizes.
      size_t p = 0;
      std::string seen;
      while (p < v.size() && v[p] != '\0') {
        const size_t end = v.find('\0', p);
        if (end == std::string::npos || end + 17 > v.size()) break;
        const std::string channel = v.substr(p, end - p);
        const uint32_t pixelType = le32(end + 1), xSampling = le32(end + 9), ySampling = le32(end + 13);
        if (name == "channels") {
          if (channel.size() != 1 || std::string_view("RGBA").find(channel[0]) == std::string_view::npos ||
              seen.find(channel[0]) != std::string::npos || (pixelType != 1 && pixelType != 2) ||
              xSampling != 1 || ySampling != 1)
            fail(value + p, where + "channel '" + channel + "' (type " + std::to_string(pixelType) +
                                ", sampling " + std::to_string(xSampling) + "x" + std::to_string(ySampling) +
                                "): only R, G, B and A, each once, HALF or FLOAT, sampling 1x1 are read");
          seen += channel[0];
        }
        p = end + 17;  // name NUL, then type, pLinear + reserved, xSampling, ySampling
      }
      if (p + 1 != v.size() || v[p] != '\0') fail(at, "channel list does not end where its attribute size says");
      if (name == "channels")
        for (char c : std::string_view("RGB"))
          if (seen.find(c) == std::string::npos)
            fail(value, where + "missing colour channel '" + std::string(1, c) +
                            "' (expected R, G, B and optionally A)");
    } else if (type == "stringvector") {
      // Each string is a 4-byte length and its bytes; OpenEXR reads them
      // until the attribute's size is used up.
      size_t p = 0;
      while (p < v.size()) {
        if (v.size() - p < 4 || le32(p) > v.size() - p - 4)
          fail(value + p, where + "string vector entry runs past the attribute's size " + std::to_string(size));
        p += 4 + le32(p);
      }
    } else if (type == "floatvector") {
      if (size % 4 != 0) fail(at, where + "float vector size " + std::to_string(size) + " is not a multiple of 4");
    } else if (type == "preview") {
      const uint64_t pw = size >= 8 ? le32(0) : 0, ph = size >= 8 ? le32(4) : 0;
      if (size < 8 || pw * ph * 4 != uint64_t(size) - 8)
        fail(at, where + "preview image of " + std::to_string(pw) + "x" + std::to_string(ph) +
                     " pixels does not fill its attribute size " + std::to_string(size));
    } else if (type == "idmanifest") {
      if (size < 8) fail(at, where + "ID manifest of " + std::to_string(size) + " bytes (8 at least expected)");
    }
    types[name] = type;
  }
  const uint64_t headerEnd = uint64_t(in.tellg()) - 1;  // its terminating NUL
  for (const auto& [name, type] : kRequiredAttributes) {
    const auto it = types.find(name);
    if (it == types.end() || it->second != type)
      fail(headerEnd, std::string("header has no attribute '") + name + "' of type " + type);
  }
  static const int kLinesPerChunk[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};  // by compression id
  if (compression >= int(std::size(kLinesPerChunk)))
    fail(headerEnd, "unknown compression " + std::to_string(compression));
  // OpenEXR 3.1 also allocates whatever size a chunk claims, so every chunk
  // of the offset table must fit in the file.
  const int64_t chunks = (int64_t(yMax) - yMin) / kLinesPerChunk[compression] + 1;
  const uint64_t table = uint64_t(in.tellg());
  if (!in || uint64_t(chunks) > (fileSize - table) / 8)
    fail(table, "offset table of " + std::to_string(chunks) + " chunks runs past the end of the file");
  std::vector<uint64_t> offsets(static_cast<size_t>(chunks));
  for (auto& o : offsets) o = uint64_t(readLe32()) | uint64_t(readLe32()) << 32;
  for (size_t i = 0; i < offsets.size(); ++i) {
    const uint64_t o = offsets[i];
    if (o > fileSize - 8) fail(table + 8 * i, "chunk " + std::to_string(i) + " starts past the end of the file");
    in.seekg(std::streamoff(o + 4));
    const auto size = int32_t(readLe32());
    if (!in || size < 0 || uint64_t(size) > fileSize - o - 8)
      fail(o, "chunk " + std::to_string(i) + " claims " + std::to_string(size) + " bytes, past the end of the file");
  }
}

}  // namespace

ImageFile readExr(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(file.string(), "", "no such image file");
  checkExrHeader(file);
  ImageFile result;
  try {
    Imf::InputFile in(file.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i dw = header.dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w * h > (int64_t(1) << 28))
      throw InputError(file.string(), "dataWindow",
                       "implausible image size " + std::to_string(w) + "x" + std::to_string(h));

    if (!in.isComplete())
      throw InputError(file.string(), "pixel data", "file is truncated or incomplete");
    // Read in bands of 256 lines (a whole number of chunks for every
    // compression), growing the image as they decode: a few-KB file whose
    // offset table claims 2^28 pixels then fails in its first band, not after
    // a 4 GB allocation.
    ImageRGBA& image = result.image;
    image.width = int(w);
    image.height = int(h);
    const size_t rowFloats = size_t(w) * 4, rowStride = rowFloats * sizeof(float);
    for (int64_t y0 = dw.min.y; y0 <= dw.max.y; y0 += 256) {
      const int64_t y1 = std::min<int64_t>(dw.max.y, y0 + 255);
      const size_t needed = size_t(y1 - dw.min.y + 1) * rowFloats;
      if (needed > image.rgba.capacity())  // doubling, but ending at exactly the image's size
        image.rgba.reserve(std::min(size_t(h) * rowFloats, std::max(needed, 2 * image.rgba.capacity())));
      image.rgba.resize(needed, 0.0f);
      Imf::FrameBuffer fb;
      char* base = reinterpret_cast<char*>(image.rgba.data()) -
                   (int64_t(dw.min.x) * 4 * int64_t(sizeof(float))) - int64_t(dw.min.y) * int64_t(rowStride);
      // A missing A channel is filled with the slice's fill value, 1.
      addSlices(fb, base, kChannelNames, 4, rowStride);
      in.setFrameBuffer(fb);
      in.readPixels(int(y0), int(y1));
    }
    for (auto it = header.begin(); it != header.end(); ++it)
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
        result.attributes[it.name()] = s->value();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file.string(), "", std::string("unreadable or malformed EXR: ") + e.what());
  }
  return result;
}

void writePngPreview(const std::filesystem::path& file, const ImageRGBA& image) {
  checkWritable(file);
  cv::Mat bgr(image.height, image.width, CV_8UC3);
  for (int y = 0; y < image.height; ++y) {
    auto* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.at(x, y);
      for (int c = 0; c < 3; ++c) {
        const float v = std::isfinite(p[c]) ? std::clamp(p[c], 0.0f, 1.0f) : 0.0f;
        row[x][2 - c] = static_cast<uchar>(std::lround(v * 255.0f));
      }
    }
  }
  writeAtomically(file, [&](const std::filesystem::path& tmp) {
    if (!cv::imwrite(tmp.string(), bgr))
      throw InputError(file.string(), "", "cannot write PNG preview");
  });
}

}  // namespace vkvr
