#include "report_viewer.h"

#include <zlib.h>

#include <bit>
#include <cstring>

#include "report_assets.h"
#include "util/error.h"

namespace vkvr::harness {

namespace {

using nlohmann::json;

static_assert(std::endian::native == std::endian::little, "the viewer reads little-endian floats");

// The planes in one byte string, and where each lies.
class PlanePacker {
 public:
  explicit PlanePacker(cv::Size size) : size_(size) {}

  // Byte-shuffled: every value's first byte, then every second byte, ...:
  // neighbouring floats share exponents and high mantissa bytes, which
  // deflate then finds.
  void addFloats(const std::string& name, const cv::Mat& plane) {
    CV_Assert(plane.type() == CV_32F && plane.size() == size_);
    const size_t n = size_t(size_.area()), offset = add(name, "f32", 4 * n);
    size_t i = 0;
    for (int y = 0; y < plane.rows; ++y) {
      const auto* row = reinterpret_cast<const unsigned char*>(plane.ptr<float>(y));
      for (int x = 0; x < plane.cols; ++x, ++i)
        for (size_t k = 0; k < 4; ++k) bytes_[offset + k * n + i] = char(row[4 * size_t(x) + k]);
    }
  }

  // Non-zero becomes 1.
  void addMask(const std::string& name, const cv::Mat& mask) {
    CV_Assert(mask.type() == CV_8U && mask.size() == size_);
    const size_t offset = add(name, "u8", size_t(size_.area()));
    size_t i = 0;
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x) bytes_[offset + i++] = mask.at<uchar>(y, x) ? 1 : 0;
  }

  const json& planes() const { return planes_; }

  // Level 1: a study writes one report per variant, and on SPX's 512² planes
  // the default level 6 took 0.24 s against 0.04 s for a 7% smaller file.
  std::string compressed() const {
    uLongf length = compressBound(uLong(bytes_.size()));
    std::string out(length, '\0');
    if (compress2(reinterpret_cast<Bytef*>(out.data()), &length, reinterpret_cast<const Bytef*>(bytes_.data()),
                  uLong(bytes_.size()), Z_BEST_SPEED) != Z_OK)
      throw InputError("", "report", "cannot compress the viewer's images");
    out.resize(length);
    return out;
  }

 private:
  size_t add(const std::string& name, const char* type, size_t length) {
    const size_t offset = bytes_.size();
    planes_.push_back({{"name", name}, {"type", type}, {"offset", offset}});
    bytes_.resize(offset + length);
    return offset;
  }

  cv::Size size_;
  std::string bytes_;
  json planes_ = json::array();
};

// JSON inside <script>: "</" must not close the element.
std::string scriptJson(const json& j) {
  std::string s = j.dump();
  for (size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 3)) s.replace(at, 2, "<\\/");
  return s;
}

}  // namespace

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) out += kAlphabet[(v >> shift) & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | (two ? uint32_t(uint8_t(bytes[i + 1])) << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string viewerHtml(const Comparison& c, const json& result, const std::vector<ReportOverlay>& overlays) {
  PlanePacker packer(c.size);
  for (const char* image : {"A", "B"})
    for (size_t k = 0; k < 3; ++k)
      packer.addFloats(std::string(image) + "." + kChannelNames[k], image[0] == 'A' ? c.channels[k].a : c.channels[k].b);
  for (const ChannelAnalysis& ch : c.channels) {
    packer.addFloats("D." + ch.name, ch.D);
    packer.addFloats("NF." + ch.name, ch.NF);
    packer.addFloats("X." + ch.name, ch.X);
    packer.addFloats("SD." + ch.name, ch.SD);
  }
  packer.addMask("mask", c.mask);
  json overlayList = json::array();
  for (size_t i = 0; i < overlays.size(); ++i) {
    const ReportOverlay& o = overlays[i];
    const std::string plane = "overlay." + std::to_string(i);
    packer.addMask(plane, o.lines);
    overlayList.push_back({{"name", o.name},
                           {"description", o.description},
                           {"rgb", {o.rgb[0], o.rgb[1], o.rgb[2]}},
                           {"plane", plane}});
  }
  const json manifest = {
      {"width", c.size.width}, {"height", c.size.height}, {"planes", packer.planes()}, {"overlays", overlayList}};
  return "<div id=\"vkvr-viewer\" hidden></div>\n<style>" + std::string(kViewerStyle) +
         "</style>\n<script type=\"application/json\" id=\"vkvr-manifest\">" + scriptJson(manifest) +
         "</script>\n<script type=\"application/json\" id=\"vkvr-result\">" + scriptJson(result) +
         "</script>\n<script type=\"application/octet-stream\" id=\"vkvr-planes\">" + base64(packer.compressed()) +
         "</script>\n<script>" + std::string(kViewerScript) + "</script>\n";
}

}  // namespace vkvr::harness
