// The comparison as JSON, with the stable keys documented in docs/harness.md:
//   nonbackground_pixels, width, height, image_a, image_b, options,
//   channels.{R,G,B,combined}.{aggregate, noise, bias, structured, dominant, shares},
//   color.{l2, linf, delta_e}, spec_diff.
// Keys are only ever added, never renamed. structured.alignment is reserved
// (an empty object) for the alignment classification.
#pragma once

#include <nlohmann/json.hpp>

#include "analysis.h"

namespace vkvr::harness {

nlohmann::json toJson(const AggregateMetrics& m);
nlohmann::json toJson(const Comparison& c);

}  // namespace vkvr::harness
