#pragma once
// Layers as forward/backward pairs over batch x channels x frames tensors. Every backward
// ACCUMULATES: parameter gradients into Parameter::grad (unless the parameter is frozen) and the
// input gradient into *dx when dx is not null (dx must already have the input's shape).
// Outputs are resized by forward; intermediate state needed by backward is kept in the layer,
// so call backward after the matching forward and before the next one.
#include <cstdint>
#include <string>
#include <vector>

#include "strider/nn/rng.h"
#include "strider/nn/tensor.h"

namespace strider::nn {

// Threads used by the layers (OpenMP over the batch, or inside Eigen's products for a batch of
// one). Results are bit-identical for the same thread count. A count above the machine's cores
// is first started once as plain threads; throws std::runtime_error "--threads N: ..." naming
// how many this process can start when that is fewer (an address-space or process limit).
void set_threads(int n);
int threads();

// One process's part of a batch split over processes (data parallelism): the batch a layer is
// given is samples first .. first + B - 1 of a batch of `total` samples. The layers that draw
// random numbers (Dropout, Unpool2's random slots) then draw the numbers of the whole batch and
// keep their own samples' ones, so each sample gets the draws it gets when one process runs the
// whole batch, and every process's generator stays in step. total = 0 (the default): the batch
// is whole. A forward pass with a batch that does not fit in the shard throws
// std::invalid_argument.
struct BatchShard {
  int first = 0, total = 0;
};
void set_batch_shard(BatchShard shard);
BatchShard batch_shard();

template <class T>
class Conv1d {
 public:
  // weight: out x in x width, bias: out. Named "<name>.weight" and "<name>.bias".
  Conv1d(const std::string& name, int in_channels, int out_channels, int width);
  Parameter<T> weight, bias;
  int in_channels() const { return in_; }
  int out_channels() const { return out_; }
  int width() const { return width_; }

  // y[b,o,t] = bias[o] + sum_{c,k} W[o,c,k] x[b,c,t+k-left], left = (width-1)/2, zero padding
  // ("same": y has x's frames). x: B x in x F -> y: B x out x F.
  void forward(const Tensor<T>& x, Tensor<T>& y);
  // x is the forward input, dy = dL/dy (B x out x F).
  void backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx);
  // Glorot-uniform weights (limit sqrt(6 / ((in + out) * width))), zero bias.
  void init(Rng& rng);

 private:
  int in_, out_, width_, left_;
  struct Scratch {
    std::vector<T> col, dw, db;
  };
  std::vector<Scratch> scratch_;  // one per thread, grown once, reused
  std::vector<T> flipped_;        // in x (out * width): W rearranged for the input gradient
  Scratch& scratch(int thread, std::size_t col_size, bool weight_grads);
};

// Max over non-overlapping pairs of frames: B x C x F -> B x C x F/2 (F even).
template <class T>
class MaxPool2 {
 public:
  void forward(const Tensor<T>& x, Tensor<T>& y);
  // Sends each output gradient to the frame that was the maximum (the first on a tie).
  void backward(const Tensor<T>& dy, Tensor<T>* dx);

 private:
  std::vector<std::uint8_t> argmax_;
};

enum class UnpoolMode : std::uint8_t {
  Repeat,      // each hidden frame to both of its two frames
  RandomSlot,  // each value to one of its two frames, chosen by the rng, the other gets 0
};
// B x C x F -> B x C x 2F.
template <class T>
class Unpool2 {
 public:
  explicit Unpool2(UnpoolMode mode = UnpoolMode::Repeat) : mode_(mode) {}
  UnpoolMode mode() const { return mode_; }
  void forward(const Tensor<T>& h, Tensor<T>& y, Rng& rng);
  void backward(const Tensor<T>& dy, Tensor<T>* dh);

 private:
  UnpoolMode mode_;
  std::vector<std::uint8_t> slot_;
};

template <class T>
class ReLU {
 public:
  void forward(const Tensor<T>& x, Tensor<T>& y);
  // x is the forward input.
  void backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx);
};

// y = x for x > 0, slope[c] * x otherwise; one slope per channel ("<name>.slope", init 0.25).
template <class T>
class PReLU {
 public:
  PReLU(const std::string& name, int channels);
  Parameter<T> slope;
  void forward(const Tensor<T>& x, Tensor<T>& y);
  void backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx);
  void init() { std::fill(slope.value.begin(), slope.value.end(), T(0.25)); }
};

// ReLU or PReLU, chosen at construction (the slope parameter exists either way; it is trained
// and saved only when PReLU is chosen, see parameters()).
template <class T>
class Rectifier {
 public:
  Rectifier(const std::string& name, int channels, bool parametric)
      : prelu_(name, channels), parametric_(parametric) {}
  bool parametric() const { return parametric_; }
  // The slope, for PReLU; nothing for ReLU.
  std::vector<Parameter<T>*> parameters() {
    return parametric_ ? std::vector<Parameter<T>*>{&prelu_.slope} : std::vector<Parameter<T>*>{};
  }
  void init() { prelu_.init(); }
  void forward(const Tensor<T>& x, Tensor<T>& y) {
    parametric_ ? prelu_.forward(x, y) : relu_.forward(x, y);
  }
  void backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx) {
    parametric_ ? prelu_.backward(x, dy, dx) : relu_.backward(x, dy, dx);
  }

 private:
  PReLU<T> prelu_;
  ReLU<T> relu_;
  bool parametric_;
};

// Inverted dropout: in training each value is kept with probability 1 - p and scaled by
// 1 / (1 - p); at inference (train = false) or with p = 0, y = x.
template <class T>
class Dropout {
 public:
  explicit Dropout(double p = 0.25) : p_(p) {}
  double p() const { return p_; }
  void forward(const Tensor<T>& x, Tensor<T>& y, bool train, Rng& rng);
  void backward(const Tensor<T>& dy, Tensor<T>* dx);

 private:
  double p_;
  bool active_ = false;
  std::vector<T> mask_;
};

}  // namespace strider::nn
