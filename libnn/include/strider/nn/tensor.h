#pragma once
// A dense batch x channels x frames tensor (row-major: frames vary fastest), and a named
// parameter with its gradient. T is float for training and inference, double for gradient checks.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace strider::nn {

template <class T>
struct Tensor {
  int batch = 0, channels = 0, frames = 0;
  std::vector<T> data;

  Tensor() = default;
  Tensor(int b, int c, int f)
      : batch(b), channels(c), frames(f), data(std::size_t(b) * c * f, T(0)) {}
  std::size_t size() const { return data.size(); }
  // Reshapes to b x c x f; reuses the storage (no allocation once it is large enough), zeroes it.
  void resize_zero(int b, int c, int f) {
    batch = b;
    channels = c;
    frames = f;
    data.assign(std::size_t(b) * c * f, T(0));
  }
  // Reshapes to b x c x f keeping whatever values the storage holds (for outputs that are about
  // to be overwritten whole); no allocation once the storage is large enough.
  void reshape(int b, int c, int f) {
    batch = b;
    channels = c;
    frames = f;
    data.resize(std::size_t(b) * c * f);
  }
  void zero() { std::fill(data.begin(), data.end(), T(0)); }
  T* sample(int b) { return data.data() + std::size_t(b) * channels * frames; }
  const T* sample(int b) const { return data.data() + std::size_t(b) * channels * frames; }
  T& at(int b, int c, int f) { return data[(std::size_t(b) * channels + c) * frames + f]; }
  T at(int b, int c, int f) const { return data[(std::size_t(b) * channels + c) * frames + f]; }
  bool same_shape(const Tensor& o) const {
    return batch == o.batch && channels == o.channels && frames == o.frames;
  }
};

// A learnable tensor: value, accumulated gradient, its checkpoint name and logical shape.
template <class T>
struct Parameter {
  std::string name;
  std::vector<int> shape;
  std::vector<T> value, grad;
  bool frozen = false;  // a frozen parameter gets no gradient and no optimizer step

  Parameter() = default;
  Parameter(std::string n, std::vector<int> s) : name(std::move(n)), shape(std::move(s)) {
    std::size_t count = 1;
    for (int d : shape) count *= std::size_t(d);
    value.assign(count, T(0));
    grad.assign(count, T(0));
  }
  std::size_t size() const { return value.size(); }
  void zero_grad() { std::fill(grad.begin(), grad.end(), T(0)); }
};

}  // namespace strider::nn
