#pragma once
// The two networks of the design (docs/design.md §4), as reusable modules over layers.h.
//
// Autoencoder (the motion manifold), shapes channels x frames per sample:
//   encode: Dropout -> Conv1d(C -> H, width) -> MaxPool2 -> PReLU|ReLU : C x F -> H x F/2
//   decode: Unpool2 -> Dropout -> Conv1d(H -> C, width), linear        : H x F/2 -> C x F
// Regressor (trajectory -> hidden units):
//   Dropout -> Conv(T -> 64, 45) -> ReLU -> Dropout -> Conv(64 -> 128, 25) -> ReLU -> Dropout
//   -> Conv(128 -> H, 15) -> MaxPool2 -> ReLU|PReLU                     : T x F -> H x F/2
// Each module keeps the intermediate tensors of its last forward pass for its backward pass.
//
// When the decoder runs without dropout (inference, or dropout 0) and unpools by repeating,
// unpool + convolution is computed in polyphase form: output frame 2s+p only ever sees hidden
// frames s-6..s+6 (width 25), with the weights of the taps that land on the same hidden frame
// summed. That is the same function with half the multiply-adds; its backward pass maps the
// gradients back onto the decoder's own weights. The polyphase weights are derived again on each
// decode, except while the decoder is frozen and parameters() / decoder_parameters() (which
// hand out write access) have not been called since the last decode.
#include <string>
#include <vector>

#include "strider/nn/layers.h"

namespace strider::nn {

enum class Activation : std::uint8_t { ReLU, PReLU };

// The largest network a module is built for: each of channels, hidden units, widths and inner
// channels at most kMaxLayerSize, and at most kMaxParameters parameters in all (the default
// autoencoder has about 0.94 M, with its polyphase decoder 1.9 M). Constructors throw
// std::invalid_argument naming the limit beyond them, before allocating.
inline constexpr int kMaxLayerSize = 16384;
inline constexpr long long kMaxParameters = 1LL << 24;

struct AutoencoderConfig {
  int channels = 73, hidden = 256, width = 25;
  double dropout = 0.25;         // on the encoder's input, while training
  double hidden_dropout = 0.25;  // on the decoder's unpooled hidden units, while training
  Activation activation = Activation::PReLU;
  UnpoolMode unpool = UnpoolMode::Repeat;
};

template <class T>
class Autoencoder {
 public:
  explicit Autoencoder(const AutoencoderConfig& config = {});
  const AutoencoderConfig& config() const { return config_; }
  // Glorot-uniform weights, zero biases, PReLU slopes 0.25.
  void init(Rng& rng);
  std::vector<Parameter<T>*> parameters();          // encoder then decoder
  std::vector<Parameter<T>*> encoder_parameters();  // "ae.enc.*", "ae.act.slope"
  std::vector<Parameter<T>*> decoder_parameters();  // "ae.dec.*"
  void set_frozen(bool frozen);

  // x: B x channels x F (F even) -> B x hidden x F/2. `train` turns dropout on.
  const Tensor<T>& encode(const Tensor<T>& x, bool train, Rng& rng);
  // h: B x hidden x F/2 -> B x channels x F.
  const Tensor<T>& decode(const Tensor<T>& h, bool train, Rng& rng);
  // Inference: encode(x, false, ·) and decode(h, false, ·) with a generator seeded 0. The
  // returned tensor is the module's own buffer: it lives until the next call of the same
  // function on this module.
  const Tensor<T>& encode(const Tensor<T>& x);
  const Tensor<T>& decode(const Tensor<T>& h);
  // After encode: accumulates the encoder's parameter gradients; dx += dL/dx when not null.
  void backward_encode(const Tensor<T>& dh, Tensor<T>* dx);
  // After decode: accumulates the decoder's parameter gradients; dh += dL/dh when not null.
  void backward_decode(const Tensor<T>& dy, Tensor<T>* dh);

 private:
  AutoencoderConfig config_;
  Dropout<T> drop_in_, drop_hidden_;
  Conv1d<T> enc_, dec_;
  Conv1d<T> poly_;           // the polyphase decoder: hidden -> 2 x channels at the hidden rate
  int poly_half_;            // taps of poly_ reach hidden frames s - poly_half_ .. s + poly_half_
  bool fused_ = false;       // whether the last decode ran in polyphase form
  bool poly_fresh_ = false;  // poly_ holds the current decoder weights (kept only while frozen)
  Tensor<T> d_poly_, g_poly_;
  void derive_polyphase_weights();
  MaxPool2<T> pool_;
  Rectifier<T> act_;
  Unpool2<T> unpool_;
  // encode: x -> dropped -> conv -> pooled -> hidden ; decode: h -> unpooled -> unpooled_dropped ->
  // out
  Tensor<T> e_dropped_, e_conv_, e_pooled_, e_hidden_, d_unpooled_, d_dropped_, d_out_;
  Tensor<T> g_a_, g_b_;  // gradient scratch
};

struct RegressorConfig {
  int inputs = 7, hidden = 256;
  std::vector<int> widths = {45, 25, 15};
  std::vector<int> channels = {64, 128};  // the two inner layers
  double dropout = 0.25;
  Activation activation = Activation::ReLU;  // of the last layer; the inner ones are ReLU
};

template <class T>
class Regressor {
 public:
  explicit Regressor(const RegressorConfig& config = {});
  const RegressorConfig& config() const { return config_; }
  void init(Rng& rng);
  std::vector<Parameter<T>*>
  parameters();  // "reg.conv1.*", "reg.conv2.*", "reg.conv3.*", "reg.act.slope"
  // t: B x inputs x F (F even) -> B x hidden x F/2.
  const Tensor<T>& forward(const Tensor<T>& t, bool train, Rng& rng);
  // Inference: forward(t, false, ·); the result lives until the next forward.
  const Tensor<T>& forward(const Tensor<T>& t);
  // After forward: accumulates the parameter gradients; dt += dL/dt when not null.
  void backward(const Tensor<T>& dh, Tensor<T>* dt);

 private:
  RegressorConfig config_;
  Dropout<T> drop1_, drop2_, drop3_;
  Conv1d<T> conv1_, conv2_, conv3_;
  ReLU<T> relu1_, relu2_;
  Rectifier<T> act_;
  MaxPool2<T> pool_;
  Tensor<T> x1_, c1_, a1_, x2_, c2_, a2_, x3_, c3_, p3_, out_;
  Tensor<T> g_a_, g_b_;
};

}  // namespace strider::nn
