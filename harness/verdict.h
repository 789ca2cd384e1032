// Which class of difference dominates (the paper's point: equal RMS, very
// different meaning). The three cumulative measures M_noise, |M_bias_overall|
// and M_struc bound the aggregate Σ|D| from above (D = X + M_bias + SD); each
// class's share is its measure divided by their sum.
#pragma once

#include <string>

namespace vkvr::harness {

struct Verdict {
  std::string dominant = "none";  // "noise", "bias", "structured", or "none" when all three are 0
  double noise = 0, bias = 0, structured = 0;  // shares, summing to 1 (0 for "none")
};

Verdict classifyDifference(double mNoise, double mBiasOverall, double mStruc);

}  // namespace vkvr::harness
