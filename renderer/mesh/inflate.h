// zlib and gzip streams (the stream's own header says which), decompressed
// with zlib as far as a reader asks: NRRD's gzip encoding and .nii.gz.
// Concatenated gzip members read as one stream, as gunzip reads them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <zlib.h>

namespace vkvr {

class Inflater {
 public:
  // data, size: the compressed bytes; file and offset (of data in the file)
  // name them in messages.
  Inflater(const uint8_t* data, size_t size, std::string file, size_t offset);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  // Decompresses the next n bytes into out; returns how many there were,
  // fewer than n only where the stream ends. InputError for corrupt or
  // truncated data, naming the compressed byte offset.
  size_t read(uint8_t* out, size_t n);
  // Reads on to the end of the stream, discarding, so that a gzip stream's
  // length and CRC are checked too; returns the number of bytes discarded.
  uint64_t skipToEnd();

  // The most that n compressed bytes can decompress to (deflate's ratio is
  // at most 1032:1): bounds a header's claim before anything is allocated.
  static uint64_t maxInflated(size_t n) { return 1032 * uint64_t(n) + 1024; }

 private:
  z_stream z_{};
  const uint8_t* data_;
  size_t size_, used_ = 0;  // used_: input bytes handed to zlib so far
  std::string file_;
  size_t offset_;
  bool ended_ = false;
};

}  // namespace vkvr
