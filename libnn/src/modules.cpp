#include "strider/nn/modules.h"

#include <algorithm>
#include <stdexcept>

namespace strider::nn {

namespace {
// g resized to the shape of `like` and zeroed: the start of an accumulated gradient.
template <class T>
Tensor<T>& zeroed_like(Tensor<T>& g, const Tensor<T>& like) {
  g.resize_zero(like.batch, like.channels, like.frames);
  return g;
}

// Hidden-frame offset of decoder tap k for output phase p (output frame 2s+p reads hidden
// frame s + offset): floor((p + k - left) / 2).
int poly_offset(int p, int k, int left) {
  const int j = p + k - left;
  return j >= 0 ? j / 2 : -((-j + 1) / 2);
}
int poly_half(int width) {
  const int left = (width - 1) / 2;
  return std::max(-poly_offset(0, 0, left), poly_offset(1, width - 1, left));
}

void check_size(const char* what, int value) {
  if (value < 1 || value > kMaxLayerSize)
    throw std::invalid_argument(std::string("network ") + what + " " + std::to_string(value) +
                                " is outside [1, " + std::to_string(kMaxLayerSize) + "]");
}

void check_parameters(const char* network, long double count) {
  if (count > (long double)kMaxParameters)
    throw std::invalid_argument(std::string("the ") + network + " would have " +
                                std::to_string((long long)count) + " parameters, more than the " +
                                std::to_string(kMaxParameters) + " limit");
}

const AutoencoderConfig& checked(const AutoencoderConfig& c) {
  check_size("channels", c.channels);
  check_size("hidden units", c.hidden);
  check_size("width", c.width);
  const long double C = c.channels, H = c.hidden, K = c.width;
  // Encoder, decoder and the decoder's polyphase form (2C outputs, at most K taps).
  check_parameters("autoencoder", C * H * K * 4 + 2 * H + 3 * C);
  return c;
}

const RegressorConfig& checked(const RegressorConfig& c) {
  check_size("inputs", c.inputs);
  check_size("hidden units", c.hidden);
  if (c.widths.size() != 3 || c.channels.size() != 2)
    throw std::invalid_argument("the regressor needs 3 widths and 2 inner channel counts");
  for (int w : c.widths) check_size("width", w);
  for (int ch : c.channels) check_size("channels", ch);
  const long double in[3] = {(long double)c.inputs, (long double)c.channels[0],
                             (long double)c.channels[1]};
  const long double out[3] = {(long double)c.channels[0], (long double)c.channels[1],
                              (long double)c.hidden};
  long double count = c.hidden;
  for (int i = 0; i < 3; ++i) count += in[i] * out[i] * c.widths[std::size_t(i)] + out[i];
  check_parameters("regressor", count);
  return c;
}
}  // namespace

template <class T>
Autoencoder<T>::Autoencoder(const AutoencoderConfig& c)
    : config_(checked(c)),
      drop_in_(c.dropout),
      drop_hidden_(c.hidden_dropout),
      enc_("ae.enc", c.channels, c.hidden, c.width),
      dec_("ae.dec", c.hidden, c.channels, c.width),
      poly_("ae.dec.poly", c.hidden, 2 * c.channels, 2 * poly_half(c.width) + 1),
      poly_half_(poly_half(c.width)),
      act_("ae.act", c.hidden, c.activation == Activation::PReLU),
      unpool_(c.unpool) {}

template <class T>
void Autoencoder<T>::derive_polyphase_weights() {
  const int C = config_.channels, H = config_.hidden, K = config_.width, left = (K - 1) / 2;
  const int P = poly_.width();
  auto& v = poly_.weight.value;
  std::fill(v.begin(), v.end(), T(0));
  for (int p = 0; p < 2; ++p)
    for (int o = 0; o < C; ++o)
      for (int c = 0; c < H; ++c) {
        const T* w = dec_.weight.value.data() + (std::size_t(o) * H + c) * K;
        T* row = v.data() + (std::size_t(p * C + o) * H + c) * P;
        for (int k = 0; k < K; ++k) row[poly_offset(p, k, left) + poly_half_] += w[k];
      }
  for (int p = 0; p < 2; ++p)
    for (int o = 0; o < C; ++o) poly_.bias.value[std::size_t(p) * C + o] = dec_.bias.value[o];
}

template <class T>
void Autoencoder<T>::init(Rng& rng) {
  enc_.init(rng);
  dec_.init(rng);
  act_.init();
}

template <class T>
std::vector<Parameter<T>*> Autoencoder<T>::encoder_parameters() {
  std::vector<Parameter<T>*> p = {&enc_.weight, &enc_.bias};
  for (auto* q : act_.parameters()) p.push_back(q);
  return p;
}

template <class T>
std::vector<Parameter<T>*> Autoencoder<T>::decoder_parameters() {
  poly_fresh_ = false;
  return {&dec_.weight, &dec_.bias};
}

template <class T>
std::vector<Parameter<T>*> Autoencoder<T>::parameters() {
  auto p = encoder_parameters();
  for (auto* q : decoder_parameters()) p.push_back(q);
  return p;
}

template <class T>
void Autoencoder<T>::set_frozen(bool frozen) {
  for (auto* p : parameters()) p->frozen = frozen;
}

// Inference has dropout off; repeat unpooling draws nothing, random unpooling draws from a
// generator seeded 0 on each call, so inference is deterministic.
template <class T>
const Tensor<T>& Autoencoder<T>::encode(const Tensor<T>& x) {
  Rng rng(0);
  return encode(x, false, rng);
}
template <class T>
const Tensor<T>& Autoencoder<T>::decode(const Tensor<T>& h) {
  Rng rng(0);
  return decode(h, false, rng);
}
template <class T>
const Tensor<T>& Regressor<T>::forward(const Tensor<T>& t) {
  Rng rng(0);
  return forward(t, false, rng);
}

template <class T>
const Tensor<T>& Autoencoder<T>::encode(const Tensor<T>& x, bool train, Rng& rng) {
  drop_in_.forward(x, e_dropped_, train, rng);
  enc_.forward(e_dropped_, e_conv_);
  pool_.forward(e_conv_, e_pooled_);
  act_.forward(e_pooled_, e_hidden_);
  return e_hidden_;
}

template <class T>
const Tensor<T>& Autoencoder<T>::decode(const Tensor<T>& h, bool train, Rng& rng) {
  fused_ = config_.unpool == UnpoolMode::Repeat && !(train && config_.hidden_dropout > 0);
  if (fused_) {
    // Derived afresh unless the decoder is frozen and its weights were not handed out since
    // the last derivation (parameters() gives write access: a load or an optimizer step).
    if (!(dec_.weight.frozen && poly_fresh_)) derive_polyphase_weights();
    poly_fresh_ = dec_.weight.frozen;
    poly_.forward(h, d_poly_);
    const int C = config_.channels, S = h.frames;
    d_out_.reshape(h.batch, C, 2 * S);
    for (int b = 0; b < h.batch; ++b)
      for (int o = 0; o < C; ++o) {
        const T* even = d_poly_.sample(b) + std::size_t(o) * S;
        const T* odd = d_poly_.sample(b) + std::size_t(C + o) * S;
        T* out = d_out_.sample(b) + std::size_t(o) * 2 * S;
        for (int s2 = 0; s2 < S; ++s2) {
          out[2 * s2] = even[s2];
          out[2 * s2 + 1] = odd[s2];
        }
      }
    d_unpooled_.reshape(h.batch, h.channels, h.frames);  // keeps h for the backward pass
    std::copy(h.data.begin(), h.data.end(), d_unpooled_.data.begin());
    return d_out_;
  }
  unpool_.forward(h, d_unpooled_, rng);
  drop_hidden_.forward(d_unpooled_, d_dropped_, train, rng);
  dec_.forward(d_dropped_, d_out_);
  return d_out_;
}

template <class T>
void Autoencoder<T>::backward_encode(const Tensor<T>& dh, Tensor<T>* dx) {
  Tensor<T>& d_pooled = zeroed_like(g_a_, e_pooled_);
  act_.backward(e_pooled_, dh, &d_pooled);
  Tensor<T>& d_conv = zeroed_like(g_b_, e_conv_);
  pool_.backward(d_pooled, &d_conv);
  if (!dx) {
    enc_.backward(e_dropped_, d_conv, nullptr);
    return;
  }
  Tensor<T>& d_dropped = zeroed_like(g_a_, e_dropped_);
  enc_.backward(e_dropped_, d_conv, &d_dropped);
  drop_in_.backward(d_dropped, dx);
}

template <class T>
void Autoencoder<T>::backward_decode(const Tensor<T>& dy, Tensor<T>* dh) {
  if (fused_) {
    const int C = config_.channels, H = config_.hidden, K = config_.width, left = (K - 1) / 2;
    const int S = d_unpooled_.frames, P = poly_.width();
    g_poly_.reshape(dy.batch, 2 * C, S);
    for (int b = 0; b < dy.batch; ++b)
      for (int o = 0; o < C; ++o) {
        const T* g = dy.sample(b) + std::size_t(o) * 2 * S;
        T* even = g_poly_.sample(b) + std::size_t(o) * S;
        T* odd = g_poly_.sample(b) + std::size_t(C + o) * S;
        for (int s2 = 0; s2 < S; ++s2) {
          even[s2] = g[2 * s2];
          odd[s2] = g[2 * s2 + 1];
        }
      }
    const bool weight_grads = !dec_.weight.frozen;
    poly_.weight.frozen = poly_.bias.frozen = !weight_grads;
    if (weight_grads) {
      poly_.weight.zero_grad();
      poly_.bias.zero_grad();
    }
    poly_.backward(d_unpooled_, g_poly_, dh);
    if (weight_grads) {
      // Each decoder tap's gradient is that of the polyphase tap it was summed into, per phase.
      for (int p = 0; p < 2; ++p)
        for (int o = 0; o < C; ++o) {
          for (int c = 0; c < H; ++c) {
            T* w = dec_.weight.grad.data() + (std::size_t(o) * H + c) * K;
            const T* row = poly_.weight.grad.data() + (std::size_t(p * C + o) * H + c) * P;
            for (int k = 0; k < K; ++k) w[k] += row[poly_offset(p, k, left) + poly_half_];
          }
          dec_.bias.grad[o] += poly_.bias.grad[std::size_t(p) * C + o];
        }
    }
    return;
  }
  if (!dh) {
    dec_.backward(d_dropped_, dy, nullptr);
    return;
  }
  Tensor<T>& d_dropped = zeroed_like(g_a_, d_dropped_);
  dec_.backward(d_dropped_, dy, &d_dropped);
  Tensor<T>& d_unpooled = zeroed_like(g_b_, d_unpooled_);
  drop_hidden_.backward(d_dropped, &d_unpooled);
  unpool_.backward(d_unpooled, dh);
}

template <class T>
Regressor<T>::Regressor(const RegressorConfig& c)
    : config_(checked(c)),
      drop1_(c.dropout),
      drop2_(c.dropout),
      drop3_(c.dropout),
      conv1_("reg.conv1", c.inputs, c.channels.at(0), c.widths.at(0)),
      conv2_("reg.conv2", c.channels.at(0), c.channels.at(1), c.widths.at(1)),
      conv3_("reg.conv3", c.channels.at(1), c.hidden, c.widths.at(2)),
      act_("reg.act", c.hidden, c.activation == Activation::PReLU) {}

template <class T>
void Regressor<T>::init(Rng& rng) {
  conv1_.init(rng);
  conv2_.init(rng);
  conv3_.init(rng);
  act_.init();
}

template <class T>
std::vector<Parameter<T>*> Regressor<T>::parameters() {
  std::vector<Parameter<T>*> p = {&conv1_.weight, &conv1_.bias,   &conv2_.weight,
                                  &conv2_.bias,   &conv3_.weight, &conv3_.bias};
  for (auto* q : act_.parameters()) p.push_back(q);
  return p;
}

template <class T>
const Tensor<T>& Regressor<T>::forward(const Tensor<T>& t, bool train, Rng& rng) {
  drop1_.forward(t, x1_, train, rng);
  conv1_.forward(x1_, c1_);
  relu1_.forward(c1_, a1_);
  drop2_.forward(a1_, x2_, train, rng);
  conv2_.forward(x2_, c2_);
  relu2_.forward(c2_, a2_);
  drop3_.forward(a2_, x3_, train, rng);
  conv3_.forward(x3_, c3_);
  pool_.forward(c3_, p3_);
  act_.forward(p3_, out_);
  return out_;
}

template <class T>
void Regressor<T>::backward(const Tensor<T>& dh, Tensor<T>* dt) {
  Tensor<T>&ga = g_a_, &gb = g_b_;
  zeroed_like(ga, p3_);
  act_.backward(p3_, dh, &ga);
  zeroed_like(gb, c3_);
  pool_.backward(ga, &gb);
  zeroed_like(ga, x3_);
  conv3_.backward(x3_, gb, &ga);  // ga = d x3
  zeroed_like(gb, a2_);
  drop3_.backward(ga, &gb);  // gb = d a2
  zeroed_like(ga, c2_);
  relu2_.backward(c2_, gb, &ga);  // ga = d c2
  zeroed_like(gb, x2_);
  conv2_.backward(x2_, ga, &gb);  // gb = d x2
  zeroed_like(ga, a1_);
  drop2_.backward(gb, &ga);  // ga = d a1
  zeroed_like(gb, c1_);
  relu1_.backward(c1_, ga, &gb);  // gb = d c1
  if (!dt) {
    conv1_.backward(x1_, gb, nullptr);
    return;
  }
  zeroed_like(ga, x1_);
  conv1_.backward(x1_, gb, &ga);
  drop1_.backward(ga, dt);
}

template class Autoencoder<float>;
template class Autoencoder<double>;
template class Regressor<float>;
template class Regressor<double>;

}  // namespace strider::nn
