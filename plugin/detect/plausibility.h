#pragma once

#include <memory>

#include "detect/detector.h"

namespace accattack {

// The plausibility detector (PlausibilityParams, detect/detector.h).
std::unique_ptr<Detector> MakePlausibilityDetector(const PlausibilityParams& p);

}  // namespace accattack
