#pragma once
// Products kept out of line where the code before the cut into stages left them out of line.
// With -march=native GCC fuses a multiply and an add into one rounding (fused multiply-add)
// wherever they meet in one function after inlining; an inlined product meets the code around
// it and rounds differently, by a bit or two in the outputs. Called through these, the stages
// give the same bits as the one long function did (checked against its outputs with cmp).
#include "strider/motion/rotation.h"

namespace strider::motion {

// a * b, as one call.
[[gnu::noinline]] inline quat unfused_product(quat a, quat b) { return a * b; }

// rotate(q, v) * scale, as one call.
[[gnu::noinline]] inline vec3 unfused_turn(quat q, vec3 v, double scale) {
  return rotate(q, v) * scale;
}

}  // namespace strider::motion
