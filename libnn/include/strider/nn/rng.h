#pragma once
// The networks draw from strider's one seeded generator (common/random.h).
#include "strider/common/random.h"

namespace strider::nn {
using strider::Rng;
}  // namespace strider::nn
