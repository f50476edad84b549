#include "strider/common/parallel.h"

namespace strider::parallel {

std::string layout(int ranks, int threads) {
  return std::to_string(ranks) + (ranks == 1 ? " rank × " : " ranks × ") + std::to_string(threads) +
         (threads == 1 ? " thread" : " threads");
}

}  // namespace strider::parallel
