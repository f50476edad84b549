#pragma once
// Adam (Kingma & Ba) with PyTorch's update: m = b1 m + (1-b1) g, v = b2 v + (1-b2) g^2,
// p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps). The step number t is passed in by
// the caller, once per optimizer step, so bias correction never depends on how many parameter
// blocks there are; moments are keyed by parameter name, so they survive a checkpoint.
#include <map>
#include <string>
#include <vector>

#include "strider/nn/tensor.h"

namespace strider::nn {

struct AdamOptions {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};

template <class T>
class Adam {
 public:
  explicit Adam(AdamOptions options = {}) : options_(options) {}
  AdamOptions& options() { return options_; }
  const AdamOptions& options() const { return options_; }
  // Updates every non-frozen parameter with its grad; step >= 1 is this step's number.
  // Throws std::invalid_argument for step < 1 or a name whose size changed.
  void step(const std::vector<Parameter<T>*>& params, long long step);

  struct Moments {
    std::vector<T> m, v;
  };
  std::map<std::string, Moments>& moments() { return moments_; }
  const std::map<std::string, Moments>& moments() const { return moments_; }

 private:
  AdamOptions options_;
  std::map<std::string, Moments> moments_;
};

// Zeroes the gradients of all the parameters.
template <class T>
void zero_grad(const std::vector<Parameter<T>*>& params) {
  for (auto* p : params) p->zero_grad();
}

}  // namespace strider::nn
