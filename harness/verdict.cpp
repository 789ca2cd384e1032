#include "verdict.h"

#include <cmath>

namespace vkvr::harness {

Verdict classifyDifference(double mNoise, double mBiasOverall, double mStruc) {
  Verdict v;
  const double bias = std::abs(mBiasOverall), total = mNoise + bias + mStruc;
  if (!(total > 0)) return v;
  v.noise = mNoise / total;
  v.bias = bias / total;
  v.structured = mStruc / total;
  // Ties go to the more serious class (structured, then bias): a tie should not hide structure.
  v.dominant = v.structured >= v.bias && v.structured >= v.noise ? "structured"
               : v.bias >= v.noise                              ? "bias"
                                                                : "noise";
  return v;
}

}  // namespace vkvr::harness
