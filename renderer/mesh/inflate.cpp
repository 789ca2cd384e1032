#include "mesh/inflate.h"

#include <algorithm>
#include <climits>
#include <vector>

#include "util/error.h"

namespace vkvr {

Inflater::Inflater(const uint8_t* data, size_t size, std::string file, size_t offset)
    : data_(data), size_(size), file_(std::move(file)), offset_(offset) {
  // 15 + 32: a zlib or a gzip header, detected.
  if (inflateInit2(&z_, 15 + 32) != Z_OK) throw InputError(file_, "byte " + std::to_string(offset_), "zlib init failed");
}

Inflater::~Inflater() { inflateEnd(&z_); }

size_t Inflater::read(uint8_t* out, size_t n) {
  size_t got = 0;
  while (got < n && !ended_) {
    if (z_.avail_in == 0) {
      if (used_ == size_)
        throw InputError(file_, "byte " + std::to_string(offset_ + used_),
                         "compressed data ends before its stream does (truncated file?)");
      const size_t chunk = std::min<size_t>(size_ - used_, UINT_MAX);
      z_.next_in = const_cast<Bytef*>(data_ + used_);
      z_.avail_in = uInt(chunk);
      used_ += chunk;
    }
    const size_t want = std::min<size_t>(n - got, UINT_MAX);
    z_.next_out = out + got;
    z_.avail_out = uInt(want);
    const int rc = inflate(&z_, Z_NO_FLUSH);
    got += want - z_.avail_out;
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow; anything else after the stream is ignored, as gunzip does.
      const size_t next = used_ - z_.avail_in;
      if (size_ - next >= 2 && data_[next] == 0x1f && data_[next + 1] == 0x8b) {
        inflateReset(&z_);
      } else {
        ended_ = true;
      }
    } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
      throw InputError(file_, "byte " + std::to_string(offset_ + used_ - z_.avail_in),
                       std::string("corrupt compressed data (zlib: ") + (z_.msg ? z_.msg : zError(rc)) + ")");
    }
  }
  return got;
}

uint64_t Inflater::skipToEnd() {
  std::vector<uint8_t> scratch(1 << 16);
  uint64_t skipped = 0;
  while (!ended_) skipped += read(scratch.data(), scratch.size());
  return skipped;
}

}  // namespace vkvr
