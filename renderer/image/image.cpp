#include "image/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <iterator>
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

// Walks the EXR header(s) before OpenEXR does: OpenEXR 3.1 allocates whatever
// size an attribute claims, so a 1 KB file claiming a 2 GB string would be a
// 2 GB allocation. Each attribute must fit in the file.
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
  auto readName = [&](const char* what) {
    std::string name;
    for (char c; in.get(c) && c != '\0';)
      if (name.size() == 255) fail(uint64_t(in.tellg()), std::string(what) + " longer than 255 bytes");
      else name += c;
    if (!in) fail(fileSize, std::string("file ends inside an attribute ") + what);
    return name;
  };
  const bool multipart = version & 0x1000, tiled = version & 0x200;
  int32_t yMin = 0, yMax = -1;
  int compression = -1;
  for (bool more = true; more;) {  // one header, or a NUL-terminated list of them when multipart
    int attributes = 0;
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
      if (name == "dataWindow" && size == 16) {
        const auto xMin = int32_t(readLe32());
        yMin = int32_t(readLe32());
        const auto xMax = int32_t(readLe32());
        yMax = int32_t(readLe32());
        // OpenEXR sizes its line buffers and offset table from the window
        // before reading any pixel: refuse absurd windows here.
        const int64_t w = int64_t(xMax) - xMin + 1, h = int64_t(yMax) - yMin + 1;
        if (w <= 0 || h <= 0 || w > (int64_t(1) << 16) || h > (int64_t(1) << 16))
          fail(value, "implausible dataWindow " + std::to_string(w) + "x" + std::to_string(h));
      } else if (name == "compression" && size == 1) {
        compression = in.get();
      } else if (type == "chlist") {
        // OpenEXR reads a channel list up to its terminating NUL, not up to
        // the attribute's size: the two must agree, or it reads on into the
        // next attribute and takes text for sizes.
        std::string v(size_t(size), '\0');
        in.read(v.data(), size);
        size_t p = 0;
        while (p < v.size() && v[p] != '\0') {
          p = v.find('\0', p);
          if (p == std::string::npos) break;
          p += 1 + 16;  // name NUL, then type, pLinear + reserved, xSampling, ySampling
        }
        if (p == std::string::npos || p + 1 != v.size())
          fail(at, "channel list does not end where its attribute size says");
      }
      in.seekg(std::streamoff(value + uint64_t(size)));
      ++attributes;
    }
    more = multipart && attributes > 0;
  }
  if (multipart || tiled || yMax < yMin || compression < 0) return;  // OpenEXR checks the rest
  // Single-part scanline file: OpenEXR 3.1 also allocates whatever size a
  // chunk claims, so every chunk of the offset table must fit in the file.
  static const int kLinesPerChunk[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};  // by compression id
  if (compression >= int(std::size(kLinesPerChunk))) fail(uint64_t(in.tellg()), "unknown compression");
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
    for (const char* name : {"R", "G", "B"})
      if (!header.channels().findChannel(name))
        throw InputError(file.string(), "channel list",
                         std::string("missing colour channel '") + name + "' (expected R, G, B and optionally A)");
    const Imath::Box2i dw = header.dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || w * h > (int64_t(1) << 28))
      throw InputError(file.string(), "dataWindow",
                       "implausible image size " + std::to_string(w) + "x" + std::to_string(h));

    if (!in.isComplete())
      throw InputError(file.string(), "pixel data", "file is truncated or incomplete");
    result.image = ImageRGBA(int(w), int(h));
    Imf::FrameBuffer fb;
    const size_t rowStride = size_t(w) * 4 * sizeof(float);
    char* base = reinterpret_cast<char*>(result.image.rgba.data()) -
                 (int64_t(dw.min.x) * 4 * int64_t(sizeof(float))) - int64_t(dw.min.y) * int64_t(rowStride);
    // A missing A channel is filled with the slice's fill value, 1.
    addSlices(fb, base, kChannelNames, 4, rowStride);
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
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
