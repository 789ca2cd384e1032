#include "image_loading.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "image/image.h"
#include "util/error.h"

namespace vkvr::harness {

namespace {
const char* const kChannel[4] = {"R", "G", "B", "A"};
}

void checkFinite(const LoadedImage& image) {
  size_t count = 0;
  int fx = -1, fy = -1, fc = -1;
  // Row-major scan, channels innermost, so "first" is the top-left-most pixel.
  for (int y = 0; y < image.size().height; ++y)
    for (int c = 0; c < int(image.planes.size()); ++c) {
      const float* row = image.planes[c].ptr<float>(y);
      for (int x = 0; x < image.size().width; ++x)
        if (!std::isfinite(row[x])) {
          if (count == 0 || y < fy || (y == fy && x < fx)) fx = x, fy = y, fc = c;
          ++count;
        }
    }
  if (count)
    throw InputError(image.file.string(),
                     "pixel (" + std::to_string(fx) + ", " + std::to_string(fy) + ") channel " + kChannel[fc],
                     std::to_string(count) + " NaN/Inf pixel value(s), the first at this position; "
                     "expected finite values");
}

LoadedImage loadImage(const std::filesystem::path& file) {
  LoadedImage out;
  out.file = file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string(), "", "no such image file");
  std::string ext = file.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".exr") {
    ImageFile exr = readExr(file);
    cv::Mat interleaved(exr.image.height, exr.image.width, CV_32FC4, exr.image.rgba.data());
    cv::split(interleaved, out.planes);  // copies out of exr before it dies
    out.attributes = std::move(exr.attributes);
  } else {
    cv::Mat m;
    try {
      m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      throw InputError(file.string(), "", std::string("unreadable image: ") + e.what());
    }
    if (m.empty()) throw InputError(file.string(), "", "unreadable image (expected EXR, PNG or TIFF)");
    double scale = 1.0;
    switch (m.depth()) {
      case CV_8U: scale = 1.0 / 255.0; break;
      case CV_16U: scale = 1.0 / 65535.0; break;
      case CV_32F: break;
      default:
        throw InputError(file.string(), "pixel type", "unsupported sample type (expected 8/16-bit integer or 32-bit float)");
    }
    cv::Mat f;
    m.convertTo(f, CV_32F, scale);
    std::vector<cv::Mat> ch;
    cv::split(f, ch);
    const cv::Mat one(f.size(), CV_32F, cv::Scalar(1.0));
    switch (ch.size()) {
      case 1: out.planes = {ch[0], ch[0].clone(), ch[0].clone(), one}; break;
      case 2: out.planes = {ch[0], ch[0].clone(), ch[0].clone(), ch[1]}; break;  // grey + alpha
      case 3: out.planes = {ch[2], ch[1], ch[0], one}; break;                    // OpenCV stores BGR
      case 4: out.planes = {ch[2], ch[1], ch[0], ch[3]}; break;
      default:
        throw InputError(file.string(), "channels", "unsupported channel count " + std::to_string(ch.size()));
    }
  }
  checkFinite(out);
  return out;
}

}  // namespace vkvr::harness
