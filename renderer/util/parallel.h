// Splitting a loop over [0, n) across the machine's hardware threads.
#pragma once

#include <cstdint>
#include <functional>

namespace vkvr {

// Runs f(begin, end) over [0, n) split into one contiguous range per
// hardware thread (one range, on the calling thread, below 4096 items per
// thread), and returns when all are done.
void parallelRanges(uint32_t n, const std::function<void(uint32_t begin, uint32_t end)>& f);

}  // namespace vkvr
